# The headless Service: no virtual IP; DNS returns one A record per ready
# pod, so a gRPC client with the round_robin policy
# (target dns:///headeye-headless.headeye.svc.cluster.local:50051) keeps a
# connection to every pod and spreads its calls over them. The server's
# --max_connection_age makes clients re-resolve, so new pods get traffic.
apiVersion: v1
kind: Service
metadata:
  name: headeye-headless
  labels:
    app.kubernetes.io/name: headeye
    app.kubernetes.io/component: server
spec:
  clusterIP: None
  # Only pods whose readiness probe says SERVING are in DNS.
  publishNotReadyAddresses: false
  selector:
    app.kubernetes.io/name: headeye
    app.kubernetes.io/component: server
  ports:
    - name: grpc
      port: 50051
      targetPort: grpc
      protocol: TCP
      appProtocol: kubernetes.io/h2c
