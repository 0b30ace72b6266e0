# klt_ambient_p2plane: klt_ambient's feature pipeline, its pose refined by dense point-to-plane alignment.
#
# Features: KLT tracks on the ambient (near-IR) image, lifted to 3D, RANSAC, then the solver
# `p2plane`: Umeyama on the inliers as the seed, refined by a few Gauss-Newton iterations that
# align the two organized range images (projective association, image-neighbourhood normals,
# Geman-McClure kernel) with the feature inliers kept in the cost so that directions the
# geometry cannot pin down (a corridor's axis) stay held by the features. When the dense part
# cannot work the feature solution is returned unchanged. With runner.deskew the solver undoes the
# host's deskew of the reference to find the pixel each point was measured in, and estimates the
# current sweep's velocity with the pose (continuous time).
#
# What to change: nodes.pose.params (row_stride / col_stride trade time for precision,
# feature_weight the balance features vs geometry); `lvo plugins describe p2plane` lists every
# parameter with its unit and bounds. Validate with `lvo check configs/klt_ambient_p2plane.yaml`.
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
