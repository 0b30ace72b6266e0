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
# ambient | range | reflectivity), nodes.pose.plugin (umeyama: features only, faster),
# runner.keyframes, and any parameter listed by `lvo plugins describe NAME`. Check with
# `lvo check FILE`.
nodes:
  image:
    kind: projector
    plugin: ambient
  features:
    kind: frontend
    plugin: klt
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
    inputs: {inliers: inliers}
runner:
  deskew: true       # undistort each scan for the motion during its sweep; p2plane refines that motion
  min_inliers: 10
