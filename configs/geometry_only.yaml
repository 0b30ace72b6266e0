# geometry_only: point-to-plane registration alone, for the degeneracy demo.
#
# The solver `p2plane` starts from the runner's constant-velocity prediction (seed: hint) and
# aligns the two organized range images with the feature terms switched off (feature_weight: 0):
# what pure geometry gives. In a corridor the motion along its axis is not observed by the
# walls, so it stays what the prediction said (compare with klt_ambient_p2plane.yaml, where the
# image features hold it). The feature pipeline still runs: the runner needs its inliers
# (runner.min_inliers) and the solver falls back to the feature solution when the dense part
# cannot work (and on the first step, which has no prediction).
#
# Validate with `lvo check configs/geometry_only.yaml`; `lvo plugins describe p2plane` lists
# every parameter.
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
    params: {seed: hint, feature_weight: 0, max_iterations: 15}
    inputs: {inliers: inliers}
runner:
  deskew: true
  min_inliers: 10
