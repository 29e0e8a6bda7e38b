# The closed loop as independent processes (docs/closed_loop.md): nbv_launch
# bringup/closed_loop.launch.yaml with NBV_ROOT (repository), NBV_SCENES (comma-separated scene
# directories), NBV_STARTS (start snippets of each scene, A:B) and NBV_LOOP_OUT (output folder) in
# the environment; NBV_STEPS (default 10) steps per episode. sensor_replay publishes the start
# snippets; candidate_generator -> vin_scorer -> view_executor then step every episode, the last
# publishing each next state on nbv/snippets and each step on nbv/episode_steps
# (`nbv_topic echo nbv/episode_steps`). The launch ends when view_executor has written
# ${NBV_LOOP_OUT}/episodes.jsonl; a view_executor that dies is restarted and resumes from its
# journal in ${NBV_LOOP_OUT}/state.
environment:
  CYCLONEDDS_URI: file://${NBV_ROOT}/bringup/cyclonedds_loopback.xml
  # LibTorch's OpenMP threads (vin_scorer) spin ~300k rounds after each forward pass by default
  # and slow the next snippet's features; libgomp reads this only at start (docs/vin.md).
  GOMP_SPINCOUNT: "20000"
processes:
  - name: view_executor
    command: [view_executor, --params, "${NBV_ROOT}/bringup/params/pipeline.yaml",
              --set, "planner.steps=${NBV_STEPS:-10}", --set, "state_dir=${NBV_LOOP_OUT}/state",
              --set, "out_dir=${NBV_LOOP_OUT}"]
    restart: on-failure
    required: true
  - name: vin_scorer
    command: [vin_scorer, --params, "${NBV_ROOT}/bringup/params/pipeline.yaml"]
    restart: on-failure
  - name: candidate_generator
    # With candidates.pruning=points, episode states are pruned against the walk's map.
    command: [candidate_generator, --params, "${NBV_ROOT}/bringup/params/pipeline.yaml",
              --set, "episode_walk_maps=true"]
    restart: on-failure
  # No store acknowledges the starts, so every start is in flight at once (max_in_flight).
  - name: sensor_replay
    command: [sensor_replay, --params, "${NBV_ROOT}/bringup/params/pipeline.yaml",
              --set, "scene_dirs=${NBV_SCENES}", --set, "snippet_range=${NBV_STARTS}",
              --set, "max_in_flight=100000"]
