# At most one pod down at a time for voluntary disruptions (node drains,
# upgrades); with minReplicas 2 in the HPA one pod always serves.
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: headeye
  labels:
    app.kubernetes.io/name: headeye
    app.kubernetes.io/component: server
spec:
  maxUnavailable: 1
  selector:
    matchLabels:
      app.kubernetes.io/name: headeye
      app.kubernetes.io/component: server
