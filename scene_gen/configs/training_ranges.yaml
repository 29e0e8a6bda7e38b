# Generator settings of the VIN training scenes (bringup/train_vin.sh; docs/vin.md, "Training data
# that varies"). Every scene draws each value from its seed: nbv_sim --ranges this-file. Keys are
# nbv_sim's parameters (nbv_sim --print-config has their meaning and units). The shifted benchmark
# (bringup/shifted_benchmark.sh) uses settings outside these ranges, on seeds training never uses.
layout.floor_plan.num_rooms: {integer: [1, 8]}
layout.floor_plan.min_room_area_m2: {uniform: [9, 14]}
layout.floor_plan.max_room_area_m2: {uniform: [16, 26]}
layout.floor_plan.min_wall_height_m: {uniform: [2.3, 2.6]}
layout.floor_plan.max_wall_height_m: {uniform: [2.7, 3.0]}
layout.floor_plan.window_probability: {uniform: [0.2, 1.0]}
layout.furniture.clutter: {uniform: [0.3, 1.8]}
walk.duration_s: {uniform: [6, 14]}
walk.walking_speed_mps: {uniform: [0.4, 0.9]}
walk.look_around_deg: {uniform: [15, 55]}
walk.pause_probability: {uniform: [0.3, 0.9]}
walk.min_eye_height_m: {uniform: [1.4, 1.6]}
walk.max_eye_height_m: {uniform: [1.65, 1.85]}
slam.wall_density_per_m2: {uniform: [15, 80]}
slam.floor_density_per_m2: {uniform: [50, 250]}
slam.ceiling_density_per_m2: {uniform: [5, 30]}
slam.furniture_density_per_m2: {uniform: [250, 1000]}
slam.clutter_density_per_m2: {uniform: [600, 2400]}
slam.detection_probability: {uniform: [0.6, 0.9]}
slam.mean_track_length: {uniform: [4, 9]}
slam.contour_density_per_m2: {uniform: [300, 1500]}
slam.contour_band_deg: {uniform: [5, 15]}
slam.bearing_std_rad: {uniform: [0.00015, 0.0004]}
slam.pixel_noise_px: {uniform: [0.1, 0.3]}
