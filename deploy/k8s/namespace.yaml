# Everything headeye runs in one namespace; kustomization.yaml puts each
# resource in it.
apiVersion: v1
kind: Namespace
metadata:
  name: headeye
  labels:
    app.kubernetes.io/name: headeye
