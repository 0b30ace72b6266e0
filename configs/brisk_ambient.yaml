# brisk_ambient: one cell of the seed study's grid {orb,brisk,klt} x {intensity,ambient,range}.
#
# Scan-to-scan odometry from 2D features on the ambient (near-IR) image: sunlight texture, independent of the laser; dark indoors and at night.
# Frontend: BRISK (scale-space corners + binary descriptors, Hamming matching with ratio test).
# Matches are lifted to 3D through each scan's xyz, filtered by RANSAC and solved in closed form.
#
# What to change: swap the frontend by editing nodes.features.plugin (orb | brisk | klt) and the
# image by editing nodes.image.plugin (intensity | ambient | range | reflectivity); see
# `lvo plugins describe NAME` for every parameter with its unit and bounds. Validate with
# `lvo check configs/brisk_ambient.yaml`.
nodes:
  image:
    kind: projector
    plugin: ambient
  features:
    kind: frontend
    plugin: brisk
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
