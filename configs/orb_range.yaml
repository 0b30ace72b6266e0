# orb_range: one cell of the seed study's grid {orb,brisk,klt} x {intensity,ambient,range}.
#
# Scan-to-scan odometry from 2D features on the range image (log-mapped): geometry edges only, works in the dark and on any profile.
# Frontend: ORB (FAST corners + rotated BRIEF, Hamming matching with ratio test).
# Matches are lifted to 3D through each scan's xyz, filtered by RANSAC and solved in closed form.
#
# What to change: swap the frontend by editing nodes.features.plugin (orb | brisk | klt) and the
# image by editing nodes.image.plugin (intensity | ambient | range | reflectivity); see
# `lvo plugins describe NAME` for every parameter with its unit and bounds. Validate with
# `lvo check configs/orb_range.yaml`.
nodes:
  image:
    kind: projector
    plugin: range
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
