# The labeling pipeline as independent processes: nbv_launch bringup/label_pipeline.launch.yaml
# with NBV_ROOT (repository), NBV_SCENES (comma-separated scene directories) and NBV_STORE (store
# directory) in the environment. The launch ends when store_writer has finalised the store.
environment:
  CYCLONEDDS_URI: file://${NBV_ROOT}/bringup/cyclonedds_loopback.xml
processes:
  - name: store_writer
    command: [store_writer, --params, "${NBV_ROOT}/bringup/params/pipeline.yaml", --set, "store_dir=${NBV_STORE}"]
    restart: on-failure
    required: true
  - name: mesh_oracle
    command: [mesh_oracle, --params, "${NBV_ROOT}/bringup/params/pipeline.yaml"]
    restart: on-failure
  - name: candidate_generator
    command: [candidate_generator, --params, "${NBV_ROOT}/bringup/params/pipeline.yaml"]
    restart: on-failure
  - name: sensor_replay
    command: [sensor_replay, --params, "${NBV_ROOT}/bringup/params/pipeline.yaml", --set, "scene_dirs=${NBV_SCENES}"]
