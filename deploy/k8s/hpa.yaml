# Scales on CPU: the server is CPU-bound (evaluating and encoding frames) and
# its memory stays flat with load (docs/deploy.md), so CPU is the signal.
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: headeye
  labels:
    app.kubernetes.io/name: headeye
    app.kubernetes.io/component: server
spec:
  scaleTargetRef:
    apiVersion: apps/v1
    kind: Deployment
    name: headeye
  minReplicas: 2
  maxReplicas: 10
  metrics:
    - type: Resource
      resource:
        name: cpu
        target:
          type: Utilization
          # Of the CPU request (250m): leaves headroom for a burst while a
          # new pod starts.
          averageUtilization: 70
  behavior:
    scaleDown:
      # Scale in slowly: every removed pod breaks its streams (clients
      # resume them, at a cost of one reconnect each).
      stabilizationWindowSeconds: 300
      policies:
        - type: Pods
          value: 1
          periodSeconds: 60
