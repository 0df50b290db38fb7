# kubectl apply -k deploy/k8s   deploys headeye into the namespace headeye.
# Point the image at your registry here (or with
# `kustomize edit set image headeye=REGISTRY/headeye:TAG`).
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
namespace: headeye
resources:
  - namespace.yaml
  - deployment.yaml
  - service.yaml
  - service-headless.yaml
  - hpa.yaml
  - pdb.yaml
images:
  - name: headeye
    newName: headeye
    newTag: "0.1.0"
