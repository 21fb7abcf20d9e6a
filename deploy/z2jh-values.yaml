# Zero to JupyterHub (the jupyterhub Helm chart, KubeSpawner) for a gearlab class: each student a
# pod with the lessons and dashboards, served through Voila. Checked against the chart's
# values.schema.yaml (see docs/classroom.md). Replace the image and the LTI values with yours:
#   helm upgrade --install gearlab jupyterhub/jupyterhub --values deploy/z2jh-values.yaml
hub:
  config:
    JupyterHub:
      authenticator_class: ltiauthenticator.lti13.auth.LTI13Authenticator
      implicit_spawn_seconds: 1
      # logging out stops the student's server; a login lasts a class day
      shutdown_on_logout: true
      cookie_max_age_days: 1
    LTI13Authenticator:
      issuer: https://moodle.example.edu              # the platform's, from its LTI registration
      client_id: ["REPLACE-WITH-CLIENT-ID"]
      authorize_url: https://moodle.example.edu/mod/lti/auth.php
      jwks_endpoint: https://moodle.example.edu/mod/lti/certs.php
      username_key: sub                               # opaque: the class log stays pseudonymous
    Authenticator:
      allow_all: true
      # the instructor logs in through the platform with their own account: the admin is their
      # LTI id (sub), never a name anyone could claim; names are lower-cased (JupyterHub's
      # normalisation) and then must be plain (no spaces, control characters or look-alikes)
      admin_users: [REPLACE-WITH-THE-INSTRUCTORS-LTI-SUB]
      username_pattern: '^[a-z0-9][a-z0-9_-]{0,63}$'
singleuser:
  image:
    # built from binder/ (its postBuild warms the numba cache into the image)
    name: registry.example.edu/gearlab
    tag: "0.2.1"
  defaultUrl: /voila/render/lessons/00_index.ipynb
  # never root: the image's user (jovyan), no way up
  uid: 1000
  fsGid: 100
  allowPrivilegeEscalation: false
  extraEnv:
    # every student's kernels write to the class view's log
    GEARLAB_CLASS_LOG: postgresql://gearlab@class-log.example.edu/class
    # a page sending changes nonstop takes a tenth of a core; a page is alone on its kernel
    GEARLAB_MAX_SHARE: "0.1"
    JUPYTER_WIDGETS_ECHO: "0"
  cmd:                               # = jupyterhub-singleuser + gearlab.serving.settings.flags("hub") (tested)
    - jupyterhub-singleuser
    - --VoilaConfiguration.show_tracebacks=False
    - --VoilaConfiguration.strip_sources=True
    - --ServerApp.kernel_manager_class=gearlab.serving.managers.CappedKernelManager
    - --CappedKernelManager.max_kernels=3
    - --MappingKernelManager.cull_idle_timeout=120
    - --MappingKernelManager.cull_interval=30
    - --MappingKernelManager.cull_connected=False
    - --KernelManager.client_class=gearlab.serving.client.RepollingKernelClient
    - --ServerApp.kernel_websocket_connection_class=gearlab.serving.meter.MeteredConnection
    - --MeteredConnection.rate=5
    - --ServerApp.terminals_enabled=False
    - --ServerApp.authorizer_class=gearlab.hubauth.VoilaOnlyAuthorizer
    - --MappingKernelManager.allowed_message_types=comm_open
    - --MappingKernelManager.allowed_message_types=comm_close
    - --MappingKernelManager.allowed_message_types=comm_msg
    - --MappingKernelManager.allowed_message_types=comm_info_request
    - --MappingKernelManager.allowed_message_types=kernel_info_request
    - --MappingKernelManager.allowed_message_types=shutdown_request
  # the server and one page ~450 MB, each further page ~170 MB, three at most (max_kernels), so
  # ~800 MB (docs/classroom.md); a run takes ~60 ms of a core
  memory:
    guarantee: 512M
    limit: 1G
  cpu:
    guarantee: 0.25
    limit: 1
  storage:
    type: none                                        # answers live in the browser and the class log
cull:
  enabled: true
  timeout: 1800
  every: 300
