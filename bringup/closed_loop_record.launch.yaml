# The closed loop recording every step into an offline store (docs/closed_loop.md): as
# closed_loop.launch.yaml, plus mesh_oracle labeling every episode state and store_writer storing
# it into ${NBV_STORE}. view_executor announces its episodes on nbv/dataset (record_to_store) and
# the workers wait for both datasets (expected_datasets=2), so store_writer finalises only once
# every state is stored; the launch ends then. ${NBV_STORE_BLOCKS} (optional, comma-separated:
# vin_features, depths, entities) adds store blocks: vin_features makes the states training data
# for `nbv_vin train --extra-train-store` (docs/vin.md, "Training on closed-loop states").
environment:
  CYCLONEDDS_URI: file://${NBV_ROOT}/bringup/cyclonedds_loopback.xml
  # LibTorch's OpenMP threads (vin_scorer) spin ~300k rounds after each forward pass by default
  # and slow the next snippet's features; libgomp reads this only at start (docs/vin.md).
  GOMP_SPINCOUNT: "20000"
processes:
  - name: view_executor
    command: [view_executor, --params, "${NBV_ROOT}/bringup/params/pipeline.yaml",
              --set, "planner.steps=${NBV_STEPS:-10}", --set, "state_dir=${NBV_LOOP_OUT}/state",
              --set, "out_dir=${NBV_LOOP_OUT}", --set, "record_to_store=true"]
    restart: on-failure
    required: true
  - name: store_writer
    command: [store_writer, --params, "${NBV_ROOT}/bringup/params/pipeline.yaml", --set, "store_dir=${NBV_STORE}",
              --set, "expected_datasets=2", --set, "store.blocks=${NBV_STORE_BLOCKS:-}"]
    restart: on-failure
    required: true
  - name: mesh_oracle
    command: [mesh_oracle, --params, "${NBV_ROOT}/bringup/params/pipeline.yaml", --set, "expected_datasets=2"]
    restart: on-failure
  - name: vin_scorer
    command: [vin_scorer, --params, "${NBV_ROOT}/bringup/params/pipeline.yaml"]
    restart: on-failure
  - name: candidate_generator
    command: [candidate_generator, --params, "${NBV_ROOT}/bringup/params/pipeline.yaml",
              --set, "expected_datasets=2", --set, "episode_walk_maps=true"]
    restart: on-failure
  - name: sensor_replay
    command: [sensor_replay, --params, "${NBV_ROOT}/bringup/params/pipeline.yaml",
              --set, "scene_dirs=${NBV_SCENES}", --set, "snippet_range=${NBV_STARTS}",
              --set, "keep_stored=true"]
