# combined: two image branches merged before RANSAC (the seed thesis's future work).
#
# ORB on the intensity (signal) image and KLT on the ambient (near-IR) image find different
# features: signal texture comes from surface reflectivity under the laser, near-IR from
# sunlight, so where one image is bland the other often is not. Both branches are lifted by one
# lift node (its `matches` port takes several inputs), RANSAC sees the union, and the solver
# fits all inliers. A branch that fails for a scan (too few features) simply contributes
# nothing. Needs a profile with both signal and near-IR (RNG19_RFL8_SIG16_NIR16, LEGACY); for
# RNG15_RFL8_NIR8 use reflectivity in place of intensity.
nodes:
  intensity_image:
    kind: projector
    plugin: intensity
  ambient_image:
    kind: projector
    plugin: ambient
  orb_features:
    kind: frontend
    plugin: orb
    inputs: {image: intensity_image}
  klt_features:
    kind: frontend
    plugin: klt
    inputs: {image: ambient_image}
  lifted:
    kind: lift
    inputs: {matches: [orb_features, klt_features]}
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
  deskew: true
