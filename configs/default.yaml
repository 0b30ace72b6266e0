# default: the pipeline `lvo run` users should start from, and the one `lvo demo` runs.
#
# KLT tracks on the ambient (near-IR) image, lifted to 3D through the range image, RANSAC, then
# the dense point-to-plane refinement (`p2plane`) seeded by the feature solution, with motion
# deskew and the current sweep's velocity estimated with the pose (continuous time): the
# accuracy of geometric registration at a fraction of its cost (README "Accuracy").
# Chosen because KLT on near-IR runs on every Ouster UDP profile (LEGACY, RNG19_RFL8_SIG16_NIR16
# and the low-data RNG15_RFL8_NIR8, which has no intensity); inputs without near-IR (KITTI/PCD
# folders) need `plugin: range` or `reflectivity` for the image node, and inputs without column
# timestamps simply skip the deskew.
#
# What to change: nodes.features.plugin (orb | brisk | klt), nodes.image.plugin (intensity |
# ambient | range | reflectivity), nodes.pose.plugin (umeyama: features only, faster; it has no
# deskew response, so the smoothing below then solves each step again), runner.keyframes,
# runner.fixed_lag_smoothing (false: every pose written as soon as its scan is solved, at about
# 1.5x the per-step rotation error; README "Pipeline configs"), and any parameter listed by
# `lvo plugins describe NAME`. Check with `lvo check FILE`.
nodes:
  image:
    kind: projector
    plugin: ambient
  features:
    kind: frontend
    plugin: klt
    # The dense refinement only needs a decent seed (and the features to hold what geometry
    # cannot, e.g. a hallway's axis): 400 tracks, a 15 px window, 10 LK iterations, started at the
    # host's predicted position on the full-resolution level (predicted_pyramid_levels 0; the
    # whole pyramid only when most tracks are lost). 1000 tracks / 21 px / 30 iterations took
    # about 3x the matching time for nearly the same result (200-scan sim walk, with the solver
    # below: 8.09 -> 8.21 mm and 0.120 -> 0.121 deg per step, drift 0.43 -> 0.40 %, ATE 0.023 ->
    # 0.021 m). Not smaller: with an 11 or 13 px window, or predicted_pyramid_levels 1, one hard
    # step of the 910-scan corridor loop (scan 186, half the matches outliers) ends 6 deg off
    # (per-step rotation RMSE 0.18 -> 0.27-0.32 deg).
    params: {max_tracks: 400, min_tracks: 200, win_size_px: 15, max_iterations: 10}
    inputs: {image: image}
  lifted:
    kind: lift
    inputs: {matches: features}
  inliers:
    kind: rejector
    plugin: ransac
    inputs: {correspondences: lifted}
  pose:
    kind: solver
    plugin: p2plane
    # The plugin's 8 Gauss-Newton iterations (6 were used while a direction of the fit was
    # frozen at random, docs/ACCURACY.md problem 9, and made no difference then; now 8 against 6:
    # per step 5.17 -> 4.88 mm on the walk, 4.45 -> 4.30 mm on the loop, 5.93 -> 5.58 mm in the
    # hallway, drift walk 0.46 -> 0.41 %, corridor loop 0.39 -> 0.33 %, but loop 0.46 -> 0.50 %;
    # about 0.7 ms more). The sample strides stay: row_stride 3 or col_stride 6 save about 1 ms
    # but cost 7 % of the per-step translation error on the walk (row_stride 3: 17 % on the
    # 1240-scan loop).
    # Normals from neighbours at least 10 cm apart: near the sensor adjacent pixels are mm apart
    # and their range noise scatters the normals (corridor loop: 5.5 -> 4.2 mm per step, drift
    # 0.97 -> 0.58 %; hallway along the axis -1.4 -> -0.7 %; urban walk 8.2 -> 8.1 mm, same
    # rotation; loop 5.3 -> 4.6 mm but drift 0.82 -> 0.92 %).
    params: {normal_min_baseline_m: 0.1}
    inputs: {inliers: inliers}
runner:
  deskew: true       # undistort each scan for the motion during its sweep; p2plane refines that motion
  min_inliers: 10
  # Every 4 scans also register the scan against a keyframe 1 m apart at most (dense, rigid) and
  # pull the chain towards it (rotation 0.35, translation 0.1 per registration): drift over
  # 10..80 m walk / corridor loop / loop 0.43 -> 0.35 %, 0.245 -> 0.18 %, 0.25 -> 0.15 % and
  # 0.023 -> 0.015, 0.0125 -> 0.0088, 0.016 -> 0.0066 deg/m; per step +0.1 mm (docs/ACCURACY.md
  # problem 14).
  keyframe_anchoring: true
  # Once the next scan is solved, each step is corrected for how the motion went through its two
  # sweeps (the change within each from the sweeps on either side, the sweep's velocity from its
  # own solve and the step after it), by the solver's first-order response to that deskew
  # (smoothing_solve_again: false; a second solve does a little better for ~5 ms more a scan).
  # Per step walk / corridor loop / loop 3.13 -> 2.38, 1.91 -> 2.96, 3.05 -> 2.55 mm and
  # 0.041 -> 0.028, 0.073 -> 0.042, 0.044 -> 0.025 deg, for about 0.15 ms; each pose is written one
  # scan (100 ms at 10 Hz) late (docs/ACCURACY.md problem 17).
  fixed_lag_smoothing: true
  smoothing_solve_again: false
