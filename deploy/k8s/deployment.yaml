# headeye-server pods. The server is stateless (every frame is a pure function
# of the request), so any pod serves any call and the Deployment scales
# horizontally (hpa.yaml). Figures behind the numbers: docs/deploy.md.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: headeye
  labels:
    app.kubernetes.io/name: headeye
    app.kubernetes.io/component: server
spec:
  # The HPA owns the replica count once it runs; this is the starting point,
  # and the PDB needs at least two to allow a voluntary disruption.
  replicas: 2
  revisionHistoryLimit: 3
  selector:
    matchLabels:
      app.kubernetes.io/name: headeye
      app.kubernetes.io/component: server
  strategy:
    type: RollingUpdate
    rollingUpdate:
      # A new pod is ready (gRPC probe SERVING) before an old one goes.
      maxSurge: 1
      maxUnavailable: 0
  template:
    metadata:
      labels:
        app.kubernetes.io/name: headeye
        app.kubernetes.io/component: server
      # Prometheus' Kubernetes service discovery scrapes pods that carry
      # these (the common relabelling convention); the endpoint is the
      # server's --metrics_listen, plain HTTP on the pod's own port 9090
      # (not in the Services: only the scraper reaches it, per pod).
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "9090"
        prometheus.io/path: /metrics
    spec:
      automountServiceAccountToken: false
      enableServiceLinks: false
      # Longer than the preStop pause (5 s) plus the server's --drain_window
      # (5 s) and --shutdown_grace (20 s below), and than the front's pause
      # (31 s), so that in-flight streams finish before the kubelet's
      # SIGKILL; tests/deploy/manifest_test.py checks the sums.
      terminationGracePeriodSeconds: 35
      securityContext:
        runAsNonRoot: true
        # The image's user (Dockerfile: USER 10001:10001).
        runAsUser: 10001
        runAsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      # Spread the replicas over nodes, so that losing a node costs one pod.
      topologySpreadConstraints:
        - maxSkew: 1
          topologyKey: kubernetes.io/hostname
          whenUnsatisfiable: ScheduleAnyway
          labelSelector:
            matchLabels:
              app.kubernetes.io/name: headeye
              app.kubernetes.io/component: server
      volumes:
        # nginx's pid file and temporary files (the root is read-only).
        - name: front-tmp
          emptyDir:
            medium: Memory
            sizeLimit: 16Mi
        # kustomize appends the content hash to the ConfigMap's name and
        # rewrites this reference, so a changed model file rolls the pods
        # (the server loads its models once, at start-up).
        - name: models
          configMap:
            name: headeye-models
      containers:
        # The front: nginx (deploy/nginx/nginx.conf, in the same image)
        # takes the clients' HTTP/2 connections and passes each call to the
        # server on loopback. It bounds what gRPC 1.51 does not: streams per
        # connection in all (a rapid-reset flood gets GOAWAY after 1000),
        # connections and calls per client address, descriptors.
        - name: front
          image: headeye:latest
          imagePullPolicy: IfNotPresent
          command: ["nginx", "-e", "stderr", "-c", "/etc/headeye/nginx.conf",
                    "-g", "daemon off;"]
          volumeMounts:
            - name: front-tmp
              mountPath: /tmp
          ports:
            - name: grpc
              containerPort: 50051
              protocol: TCP
          # Native gRPC probes (Kubernetes 1.24+) ask grpc.health.v1.Health
          # through the front, so they see both: the server answers SERVING
          # while up and NOT_SERVING from SIGTERM on (its drain window), so a
          # stopping pod leaves the Service's endpoints while it still serves.
          startupProbe:
            grpc:
              port: 50051
            periodSeconds: 1
            failureThreshold: 30
          readinessProbe:
            grpc:
              port: 50051
            periodSeconds: 2
            timeoutSeconds: 2
            failureThreshold: 1
          livenessProbe:
            tcpSocket:
              port: 50051
            periodSeconds: 10
            timeoutSeconds: 2
            failureThreshold: 3
          lifecycle:
            # SIGTERM is nginx's fast stop, which would cut the streams the
            # server is still finishing: the front outlives the server's
            # preStop pause, drain window and shutdown grace (5 + 5 + 20 s).
            preStop:
              exec:
                command: ["sleep", "31"]
          resources:
            requests:
              cpu: 50m
              memory: 16Mi
            limits:
              cpu: 500m
              memory: 64Mi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            runAsNonRoot: true
            privileged: false
            capabilities:
              drop: ["ALL"]
        - name: headeye-server
          # kustomization.yaml's images: entry sets the registry and tag.
          image: headeye:latest
          imagePullPolicy: IfNotPresent
          # The image's ENTRYPOINT is headeye-server; these replace its CMD.
          args:
            # Loopback only: every call comes through the front.
            - --listen=127.0.0.1:50052
            # Per HTTP/2 connection; a client that needs more streams opens
            # more connections (gRPC does so itself).
            - --max_concurrent_streams=100
            # In-flight streams get this long after SIGTERM, then are
            # cancelled (the CLI resumes them elsewhere from the next frame).
            - --shutdown_grace=20s
            # Each connection is closed (GOAWAY) after this age, so clients
            # re-resolve the headless Service and spread over pods added by a
            # scale-out instead of staying on the old ones.
            - --max_connection_age=5m
            # Calls running on a connection past its age get this long (a
            # clip read in real time lasts at most about 62 s).
            - --max_connection_age_grace=2m
            # Refuse (RESOURCE_EXHAUSTED) beyond this many calls in flight;
            # a held stream costs up to ~260 KiB against the 256 Mi limit.
            - --max_calls_total=250
            # Every call comes through the front: the client a share is
            # counted against is the address the front forwards.
            - --client_metadata_key=x-headeye-client
            # Idle connections (probes, finished clients) close after this.
            - --max_connection_idle=2m
            # Prometheus text exposition at :9090/metrics (annotations above).
            - --metrics_listen=0.0.0.0:9090
            # No schema browsing in production (grpcurl/buf curl need it).
            - --reflection=false
            # One JSON object per line for the cluster's log pipeline.
            - --log_format=json
            - --log_level=info
            # A calibrated model (docs/calibration.md) served beside the
            # built-in paper tables: requests select it with model "studio".
            # The file comes from the ConfigMap headeye-models
            # (kustomization.yaml's configMapGenerator, from
            # models/studio.json), mounted read-only at /models.
            - --model=studio=/models/studio.json
          volumeMounts:
            - name: models
              mountPath: /models
              readOnly: true
          # The server's own liveness, on loopback (the kubelet's gRPC probe
          # cannot reach 127.0.0.1), with the CLI's health check.
          livenessProbe:
            exec:
              command: ["/usr/local/bin/headeye", "health",
                        "--target=127.0.0.1:50052", "--deadline=2s"]
            periodSeconds: 10
            timeoutSeconds: 3
            failureThreshold: 3
          lifecycle:
            # Endpoint removal and SIGTERM race each other; the pause keeps
            # the server accepting calls until the kube-proxies and client
            # resolvers have dropped the pod.
            preStop:
              exec:
                command: ["sleep", "5"]
          resources:
            requests:
              cpu: 250m
              memory: 64Mi
            limits:
              cpu: "1"
              memory: 256Mi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            runAsNonRoot: true
            privileged: false
            capabilities:
              drop: ["ALL"]
