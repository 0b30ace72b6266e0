# orb_intensity: one cell of the seed study's grid {orb,brisk,klt} x {intensity,ambient,range}.
#
# Scan-to-scan odometry from 2D features on the signal (intensity) image: strongest texture on most scenes; not available on the RNG15_RFL8_NIR8 profile (use reflectivity there).
# Frontend: ORB (FAST corners + rotated BRIEF, Hamming matching with ratio test).
# Matches are lifted to 3D through each scan's xyz, filtered by RANSAC and solved in closed form.
#
# What to change: swap the frontend by editing nodes.features.plugin (orb | brisk | klt) and the
# image by editing nodes.image.plugin (intensity | ambient | range | reflectivity); see
# `lvo plugins describe NAME` for every parameter with its unit and bounds. Validate with
# `lvo check configs/orb_intensity.yaml`.
nodes:
  image:
    kind: projector
    plugin: intensity
  features:
    kind: frontend
    plugin: orb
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
    plugin: umeyama
    inputs: {inliers: inliers}
runner:
  min_inliers: 10
