# swap_foxglove: swap's topics and its 3D scene for Foxglove, over the Foxglove WebSocket protocol
# (`swap_foxglove --help`). In Foxglove: Open connection, Foxglove WebSocket, ws://<address>:<port>.
address: 127.0.0.1           # listen here only (`--address`); 0.0.0.0 shows every topic to the network (no authentication)
port: 8765                   # TCP port (`--port`), Foxglove's default; 0 = any free port, logged at start
max_clients: 8               # connections at most; more are refused (503)
send_buffer_limit_mb: 10     # [MB] queued per client; beyond, its messages are dropped and it is warned
scene_rate_hz: 5.0           # /tf, /scene/camera and /scene/paths this often
mesh_resend_s: 5.0           # [s] every mesh again after this long, for clients that joined late
map_period_s: 2.0            # [s] /scene/map (the occupied voxels) at most this often
max_map_points: 200000       # occupied voxels in /scene/map at most
commands: false              # accept mission commands from Foxglove clients on /swap/command (JSON {"command": "pause", "confirm": "pause"}); under DDS-Security only with an operator identity (SWAP_IDENTITY)
