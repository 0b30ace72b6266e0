# default: the pipeline `lvo run` users should start from, and the one `lvo demo` runs.
#
# ORB features on the intensity (signal) image, lifted to 3D through the range image, RANSAC,
# closed-form Umeyama. Chosen from the seed grid ({orb,brisk,klt} x {intensity,ambient,range})
# for its speed/accuracy balance; see the README's benchmark table.
#
# What to change: nodes.features.plugin (orb | brisk | klt), nodes.image.plugin (intensity |
# ambient | range | reflectivity — RNG15_RFL8_NIR8 recordings have no intensity, use reflectivity),
# and any parameter listed by `lvo plugins describe NAME`. Check with `lvo check FILE`.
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
