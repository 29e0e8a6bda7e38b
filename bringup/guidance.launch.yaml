# Live next-view guidance on a recording without a GT mesh (docs/guidance.md): nbv_launch
# bringup/guidance.launch.yaml with NBV_ROOT (repository) and NBV_SCENES (the recording directory,
# ASE, MPS or ATEK layout) in the environment; NBV_SPEED (default 1) scales the replay and
# NBV_STRIDE (default 10 frames: one update per second; 1 = 10 Hz) sets the update rate.
# sensor_replay replays at the recording's own pace, as the device would; candidate_generator
# prunes candidates against the point map, vin_scorer scores them and publishes one
# recommendation per update on nbv/next_view (`nbv_topic echo nbv/next_view`), and
# guidance_server shows them live on http://127.0.0.1:${NBV_GUIDANCE_PORT:-8765}/. The launch
# ends when the replay is over.
environment:
  CYCLONEDDS_URI: file://${NBV_ROOT}/bringup/cyclonedds_loopback.xml
  # LibTorch's OpenMP threads (vin_scorer) spin ~300k rounds after each forward pass by default
  # and slow the next snippet's features; libgomp reads this only at start (docs/vin.md).
  GOMP_SPINCOUNT: "20000"
processes:
  - name: guidance_server
    command: [guidance_server, --params, "${NBV_ROOT}/bringup/params/pipeline.yaml",
              --set, "port=${NBV_GUIDANCE_PORT:-8765}"]
    restart: on-failure
  - name: vin_scorer
    command: [vin_scorer, --params, "${NBV_ROOT}/bringup/params/pipeline.yaml",
              --set, "snippets.stride_frames=${NBV_STRIDE:-10}"]
    restart: on-failure
  - name: candidate_generator
    command: [candidate_generator, --params, "${NBV_ROOT}/bringup/params/pipeline.yaml",
              --set, "snippets.stride_frames=${NBV_STRIDE:-10}"]
    restart: on-failure
  - name: sensor_replay
    command: [sensor_replay, --params, "${NBV_ROOT}/bringup/params/pipeline.yaml",
              --set, "scene_dirs=${NBV_SCENES}", --set, "pace=realtime",
              --set, "speed=${NBV_SPEED:-1}", --set, "snippets.stride_frames=${NBV_STRIDE:-10}"]
    required: true
