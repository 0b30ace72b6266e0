# default: the pipeline `lvo run` users should start from, and the one `lvo demo` runs.
#
# KLT tracks on the ambient (near-IR) image, lifted to 3D through the range image, RANSAC,
# closed-form Umeyama: klt_ambient of the seed grid ({orb,brisk,klt} x {intensity,ambient,range}).
# Chosen because it runs on every Ouster UDP profile (LEGACY, RNG19_RFL8_SIG16_NIR16 and the
# low-data RNG15_RFL8_NIR8, which has no intensity) and was the fastest of the accurate cells on
# the real OS-1-128 sample (see the README's benchmark table).
#
# What to change: nodes.features.plugin (orb | brisk | klt), nodes.image.plugin (intensity |
# ambient | range | reflectivity — RNG15_RFL8_NIR8 recordings have no intensity, use reflectivity),
# and any parameter listed by `lvo plugins describe NAME`. Check with `lvo check FILE`.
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
    plugin: umeyama
    inputs: {inliers: inliers}
runner:
  min_inliers: 10
