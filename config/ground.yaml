# swap_ground: the ground station's web view of the mission (`swap_ground --help`).
http_port: 8080                  # TCP port of the page (`--http-port`); 0 = any free port, logged at start
bind_address: 127.0.0.1          # listen here only (`--bind-address`); 0.0.0.0 shows the page (and its command buttons) to the network
web_root: ""                     # the page's files (`--web-root`); "" = the installed page (<data dir>/web)
replay: ""                       # serve this report directory of a finished mission instead of live DDS data (`--replay`)
command_timeout_s: 5.0           # [s wall] wait this long for the supervisor's answer to a command from the page
operator_identity: ""            # under DDS-Security: the page's commands go out as this operator identity (SWAP_PKI_DIR/identities/NAME, role operator); "" = swap_ground's own, which a ground identity may not command with (buttons answer 403)
max_body_bytes: 4096             # larger request bodies are refused (413)
allowed_hosts: []                # host names or addresses the page is opened by, besides loopback and bind_address (with 0.0.0.0: this host's names); other Host headers are refused (421, against DNS rebinding)
max_event_streams: 4             # open pages (event streams) at most, of the server's 8 threads; more answer 503
max_voxels: 200000               # occupied voxels sent to the page at most (the count is always exact)
max_series_points: 400           # per coverage-over-time series; older points are thinned beyond this
heartbeat_timeout_s: 2.0         # [s wall] a service whose heartbeat is older is shown as lost
