# The normal Service: one virtual IP for clients that open short-lived
# connections or sit behind an L7 proxy that balances HTTP/2 per request.
# A long-lived gRPC channel to this IP is pinned to the one pod its single
# connection reached; such clients should use service-headless.yaml.
apiVersion: v1
kind: Service
metadata:
  name: headeye
  labels:
    app.kubernetes.io/name: headeye
    app.kubernetes.io/component: server
spec:
  type: ClusterIP
  selector:
    app.kubernetes.io/name: headeye
    app.kubernetes.io/component: server
  ports:
    - name: grpc
      port: 50051
      targetPort: grpc
      protocol: TCP
      appProtocol: kubernetes.io/h2c
