/* lidarvo plugin ABI — the only types that cross a plugin library boundary.
 *
 * Rules (ARCHITECTURE.md "The plugin boundary"):
 *  - C types only: plain structs of views, function tables, opaque instance handles.
 *  - Versioning: a library reports the LVO_ABI_MAJOR/MINOR it was built with. The host refuses a
 *    library whose major differs from its own or whose minor is newer than its own.
 *  - Every struct begins with `uint32_t struct_size` and only ever grows at the end. A reader
 *    touches a trailing field only if struct_size covers it (LVO_HAS_FIELD).
 *  - Whoever allocates frees. Outputs written by a plugin are owned by the plugin instance and
 *    stay valid until that instance's next call or its destruction. Inputs are owned by the host
 *    and are valid only during the call.
 *  - No exception crosses: every function returns an lvo_status; on failure the instance's
 *    last_error() explains it (the C++ wrapper in plugin.hpp does this for you).
 *
 * Units: metres, radians unless a name says otherwise (_deg, _mm, _ns). Poses are 4x4 row-major
 * homogeneous transforms T_a_b mapping points expressed in frame b into frame a.
 */
#ifndef LVO_SDK_ABI_H
#define LVO_SDK_ABI_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/** ABI version this header describes. Bump MINOR for appended fields/functions, MAJOR for any
 *  incompatible change (which should never be needed). */
#define LVO_ABI_MAJOR 1
#define LVO_ABI_MINOR 3

/** Name of the one function every plugin library exports (type lvo_plugin_library_fn). */
#define LVO_PLUGIN_ENTRY_POINT "lvo_plugin_library"

/** True if a struct whose struct_size is `s->struct_size` contains `field`. */
#define LVO_HAS_FIELD(s, type, field) \
  ((s)->struct_size >= offsetof(type, field) + sizeof(((type*)0)->field))

#if defined(_WIN32)
#define LVO_PLUGIN_EXPORT __declspec(dllexport)
#else
#define LVO_PLUGIN_EXPORT __attribute__((visibility("default")))
#endif

/* ----------------------------------------------------------------------------------------- */
/* Status codes                                                                              */

typedef int32_t lvo_status;
#define LVO_OK 0
/** Generic failure; last_error() has the message. */
#define LVO_ERROR_GENERIC 1
/** An input violates the contract (null pointer, wrong pixel format, size mismatch). */
#define LVO_ERROR_INVALID_INPUT 2
/** Not enough data to produce a result (too few features, inliers; degenerate geometry).
 *  Not a bug: the host falls back (e.g. constant-velocity prediction) and goes on. */
#define LVO_ERROR_INSUFFICIENT_DATA 3
/** A parameter value was rejected by create(). */
#define LVO_ERROR_BAD_PARAMETER 4
/** The input lacks something this plugin needs (e.g. the scan has no signal channel). */
#define LVO_ERROR_MISSING_CHANNEL 5

/* ----------------------------------------------------------------------------------------- */
/* Plugin kinds                                                                              */

typedef uint32_t lvo_plugin_kind;
#define LVO_KIND_PROJECTOR 1        /**< scan -> image + validity mask */
#define LVO_KIND_FEATURE_FRONTEND 2 /**< (previous frame, current frame) -> 2D correspondences */
#define LVO_KIND_OUTLIER_REJECTOR 3 /**< 3D-3D correspondences -> inlier set */
#define LVO_KIND_POSE_SOLVER 4      /**< inlier correspondences -> relative pose + quality */

/* ----------------------------------------------------------------------------------------- */
/* Data views                                                                                */

typedef uint32_t lvo_pixel_format;
#define LVO_PIXEL_U8 1  /**< uint8_t per pixel */
#define LVO_PIXEL_U16 2 /**< uint16_t per pixel */
#define LVO_PIXEL_F32 3 /**< float per pixel */

/** A 2D single-channel image. Row r starts at (const uint8_t*)data + r * stride_bytes. */
typedef struct lvo_image_view {
  uint32_t struct_size;
  int32_t width;
  int32_t height;
  int32_t stride_bytes;
  lvo_pixel_format format;
  const void* data;
} lvo_image_view;

/** An organized, destaggered scan (H x W; the pixel in row r, column c is at index r * width + c;
 *  row 0 = top beam; column 0 behind the sensor, azimuth decreasing with the column index). Channel
 *  pointers are NULL when the recording lacks that channel. All arrays are owned by the host. */
typedef struct lvo_scan_view {
  uint32_t struct_size;
  int32_t height;                      /**< H, beams */
  int32_t width;                       /**< W, columns */
  const float* range_m;                /**< H*W, metres, 0 = no return */
  const uint16_t* signal;              /**< H*W, signal photons, or NULL */
  const uint16_t* near_ir;             /**< H*W, near-IR (ambient) photons, or NULL */
  const uint16_t* reflectivity;        /**< H*W, calibrated reflectivity, or NULL */
  const float* xyz_m;                  /**< H*W*3, os_sensor frame, metres */
  const uint8_t* valid;                /**< H*W, 1 = valid return */
  const int64_t* column_timestamp_ns;  /**< W, by staggered column (measurement id), sensor clock */
  const int32_t* pixel_shift_by_row;   /**< H, destagger shift (pixel (r,c) fired at column (c-shift[r]) mod W) */
  const char* udp_profile;             /**< e.g. "RNG19_RFL8_SIG16_NIR16" */
  uint64_t scan_index;                 /**< 0-based index of the scan in its recording */
} lvo_scan_view;

/** One projected frame as seen by a feature frontend. `frame_id` identifies the frame for the
 *  frontend's caches: the same id always denotes the same image (the host never reuses ids). */
typedef struct lvo_frame_view {
  uint32_t struct_size;
  uint64_t frame_id;
  int64_t timestamp_ns;
  lvo_image_view image; /**< the projected image (U8, U16 or F32) */
  lvo_image_view mask;  /**< U8, same size, non-zero = pixel usable */
  const lvo_scan_view* scan; /**< the scan the image came from (may be NULL) */
} lvo_frame_view;

/** A match between a pixel of the previous (reference) frame and one of the current frame.
 *  Pixel coordinates are continuous: (0.5, 0.5) is the centre of pixel (row 0, column 0);
 *  u is the column (horizontal), v the row. */
typedef struct lvo_correspondence_2d {
  float u_prev, v_prev;
  float u_cur, v_cur;
  float score; /**< frontend-specific quality, larger is better (e.g. 1 - ratio) */
} lvo_correspondence_2d;

/** A 3D-3D correspondence in the sensor frames of the two scans. */
typedef struct lvo_correspondence_3d {
  double p_prev[3]; /**< metres, frame of the previous scan */
  double p_cur[3];  /**< metres, frame of the current scan */
  double weight;    /**< >= 0, relative confidence (1 = nominal) */
} lvo_correspondence_3d;

/** Optional prediction given to stateful stages (e.g. from constant velocity). */
typedef struct lvo_motion_hint {
  uint32_t struct_size;
  int32_t has_prediction;   /**< 0: nothing known */
  double T_prev_cur[16];    /**< predicted motion, row-major */
} lvo_motion_hint;

/** Output of a frontend: plugin-owned, valid until its next call. */
typedef struct lvo_correspondences_2d_out {
  uint32_t struct_size;
  const lvo_correspondence_2d* data;
  uint64_t count;
  uint64_t num_features_prev; /**< features/tracks available in the previous frame (diagnostics) */
  uint64_t num_features_cur;  /**< features detected/tracked in the current frame (diagnostics) */
  double detect_ms;           /**< time spent detecting/describing this call (0 if not measured) */
  double match_ms;            /**< time spent matching/tracking this call (0 if not measured) */
} lvo_correspondences_2d_out;

/** Input of a rejector. */
typedef struct lvo_reject_input {
  uint32_t struct_size;
  const lvo_correspondence_3d* correspondences;
  uint64_t count;
  const lvo_motion_hint* hint; /**< may be NULL */
} lvo_reject_input;

/** Output of a rejector: plugin-owned, valid until its next call. */
typedef struct lvo_inliers_out {
  uint32_t struct_size;
  const uint32_t* indices; /**< into the input correspondences, ascending */
  uint64_t count;
  int32_t has_model;       /**< 1 if T_prev_cur holds the model the inliers agree with */
  double T_prev_cur[16];
  uint32_t iterations;     /**< work done (diagnostics) */
} lvo_inliers_out;

/** Input of a pose solver. */
typedef struct lvo_solve_input {
  uint32_t struct_size;
  const lvo_correspondence_3d* correspondences;
  uint64_t count;
  const uint32_t* indices;       /**< subset to use, or NULL for all */
  uint64_t index_count;
  const double* T_prev_cur_init; /**< 16 doubles, initial guess (e.g. the rejector's model), or NULL */
  const lvo_scan_view* scan_prev; /**< for solvers that also use the raw scans; may be NULL */
  const lvo_scan_view* scan_cur;  /**< may be NULL */
  /* ABI 1.1 */
  const lvo_motion_hint* hint;    /**< the runner's motion prediction for this step, or NULL */
  /** `count` entries, or NULL: when each correspondence's current point was fired, seconds after
   *  scan_cur's timestamp (its column-0 time). Given only when the host deskews the scans: then
   *  scan_prev is undistorted with its estimated sweep velocity and scan_cur (and the points)
   *  with the velocity in `deskew_velocity_cur`, and a continuous-time solver may estimate the
   *  rest (lvo_pose_out.sweep_velocity_correction). */
  const double* time_cur_s;
  double deskew_velocity_cur[6];  /**< (angular rad/s, linear m/s) in the cur frame, applied to scan_cur */
  /** The same for scan_prev (its own frame). A point fired tau s after its scan's timestamp was
   *  moved by Exp(angular * tau) p + linear * tau; a dense solver that projects points into the
   *  organized grid undoes this to find the pixel a point was measured in. */
  double deskew_velocity_prev[6];
  /* ABI 1.2 */
  /** How those velocities change within the sweep (angular rad/s^2, linear m/s^2; zero = constant
   *  velocity; runner.deskew_two_pass and runner.fixed_lag_smoothing set them): the point fired
   *  tau s after its scan's timestamp was moved by Exp(angular * tau + angular_change * b) p +
   *  linear * tau + linear_change * b with b = tau (tau - D) / 2, D = the last column's time after
   *  the first. */
  double deskew_change_cur[6];
  double deskew_change_prev[6];
} lvo_solve_input;

/** Output of a pose solver. */
typedef struct lvo_pose_out {
  uint32_t struct_size;
  double T_prev_cur[16];  /**< p_prev = T_prev_cur * p_cur */
  double rmse_m;          /**< residual RMS over the used correspondences */
  double condition;       /**< how well the data pin the motion down, in [0, 1], 0 = degenerate; solver-specific
                               (umeyama: (l0+l1)/(l1+l2) of the eigenvalues l0<=l1<=l2 of the centred point
                               spread, 0 = collinear, a flat non-collinear set is fine; p2plane: smallest /
                               largest eigenvalue of its normal equations, rotation scaled by the RMS range) */
  uint64_t num_used;      /**< correspondences used */
  /* ABI 1.1 */
  /** 1 if the solver estimated the velocity of the cur sensor during its sweep (needs
   *  lvo_solve_input.time_cur_s): the host then re-deskews scan_cur with deskew_velocity_cur +
   *  this correction before it serves as the next reference. */
  int32_t has_sweep_velocity;
  double sweep_velocity_correction[6]; /**< (angular rad/s, linear m/s) in the cur frame */
  /* ABI 1.3 */
  /** 1 if deskew_response is set (a continuous-time solver that reported has_sweep_velocity). */
  int32_t has_deskew_response;
  /** Row-major 12 x 18, first order: how the solution would move had the host deskewed the scans
   *  differently. Rows: the left increment of T_prev_cur (rotation rad, translation m;
   *  T <- Exp(xi) T), then sweep_velocity_correction (6). Columns: a delta of deskew_change_prev
   *  (6), of deskew_change_cur (6), of deskew_velocity_cur (6; the correction is relative to it,
   *  so it moves the solver's prior on the sweep velocity). The host uses it to correct a step
   *  once the next scan tells how the motion went through these sweeps, without solving again. */
  double deskew_response[216];
} lvo_pose_out;

/* ----------------------------------------------------------------------------------------- */
/* Parameters                                                                                */

typedef uint32_t lvo_param_type;
#define LVO_PARAM_BOOL 1
#define LVO_PARAM_INT 2
#define LVO_PARAM_DOUBLE 3
#define LVO_PARAM_STRING 4

/** Declaration of one parameter. Strings are static storage of the library. */
typedef struct lvo_param_desc {
  uint32_t struct_size;
  const char* name;
  lvo_param_type type;
  double default_number;      /**< default for BOOL (0/1), INT and DOUBLE */
  const char* default_string; /**< default for STRING */
  double min_value;           /**< inclusive bound for INT/DOUBLE (-inf: none) */
  double max_value;           /**< inclusive bound for INT/DOUBLE (+inf: none) */
  const char* choices;        /**< STRING: '|'-separated allowed values, or NULL for any */
  const char* unit;           /**< e.g. "m", "px", "deg", "" for unitless */
  const char* doc;            /**< one sentence: what it does and when to change it */
} lvo_param_desc;

/** A parameter value handed to create(). The host validates every value against the schema
 *  and passes all declared parameters (defaults filled in). */
typedef struct lvo_param_value {
  const char* name;
  lvo_param_type type;
  int64_t int_value;       /**< BOOL and INT */
  double double_value;     /**< DOUBLE */
  const char* string_value; /**< STRING */
} lvo_param_value;

/* ----------------------------------------------------------------------------------------- */
/* Instances and their function tables                                                        */

/** Functions every instance has, first member of every kind's vtable. */
typedef struct lvo_instance_base_vtable {
  uint32_t struct_size; /**< size of the WHOLE kind-specific vtable (e.g. sizeof(lvo_projector_vtable)) */
  void (*destroy)(void* self);
  /** Message of the last failed call; owned by the instance, valid until its next call. */
  const char* (*last_error)(void* self);
  /** Forget all state kept across frames (a new sequence starts). */
  lvo_status (*reset)(void* self);
} lvo_instance_base_vtable;

typedef struct lvo_projector_vtable {
  lvo_instance_base_vtable base;
  /** Project `scan` to an image and a U8 mask of the same size (non-zero = usable pixel).
   *  Outputs are owned by the instance. */
  lvo_status (*project)(void* self, const lvo_scan_view* scan, lvo_image_view* image_out,
                        lvo_image_view* mask_out);
} lvo_projector_vtable;

typedef struct lvo_frontend_vtable {
  lvo_instance_base_vtable base;
  /** Correspondences from `prev` to `cur`. A frontend may cache per-frame results under
   *  frame_id (ORB: descriptors of prev; KLT: tracks that live across many frames). */
  lvo_status (*match)(void* self, const lvo_frame_view* prev, const lvo_frame_view* cur,
                      const lvo_motion_hint* hint, lvo_correspondences_2d_out* out);
  /* ABI 1.1 (optional: NULL, or absent when base.struct_size does not cover it) */
  /** Do the per-frame work that needs no other frame (detect, describe, build a pyramid) for
   *  `frame` ahead of the match() that will use it, so a pipelined host can run it for scan k+1
   *  on another thread while match() of scan k runs. The host may call prepare() concurrently
   *  with match() (never with itself, reset() or destroy()); the frame's buffers are valid only
   *  during the call. The result must be identical to not calling it. */
  lvo_status (*prepare)(void* self, const lvo_frame_view* frame);
} lvo_frontend_vtable;

typedef struct lvo_rejector_vtable {
  lvo_instance_base_vtable base;
  lvo_status (*reject)(void* self, const lvo_reject_input* input, lvo_inliers_out* out);
} lvo_rejector_vtable;

typedef struct lvo_solver_vtable {
  lvo_instance_base_vtable base;
  lvo_status (*solve)(void* self, const lvo_solve_input* input, lvo_pose_out* out);
} lvo_solver_vtable;

/** What create() hands back: an opaque handle and its kind-specific vtable (one of the
 *  lvo_*_vtable structs above, chosen by the descriptor's kind). */
typedef struct lvo_instance {
  uint32_t struct_size;
  void* self;
  const void* vtable;
} lvo_instance;

/* ----------------------------------------------------------------------------------------- */
/* Descriptors and the entry point                                                            */

typedef struct lvo_plugin_descriptor {
  uint32_t struct_size;
  lvo_plugin_kind kind;
  const char* name;        /**< unique per kind among all loaded libraries, e.g. "orb" */
  const char* version;     /**< the plugin's own version, e.g. "1.2.0" */
  const char* description; /**< one line */
  const lvo_param_desc* params;
  uint32_t param_count;
  /** Make an instance. On failure returns non-OK and writes a NUL-terminated message of at
   *  most error_capacity bytes to error_message. */
  lvo_status (*create)(const lvo_param_value* values, uint32_t value_count, lvo_instance* out,
                       char* error_message, size_t error_capacity);
} lvo_plugin_descriptor;

typedef struct lvo_library_descriptor {
  uint32_t struct_size;
  uint32_t abi_major; /**< LVO_ABI_MAJOR the library was built with */
  uint32_t abi_minor; /**< LVO_ABI_MINOR the library was built with */
  const char* library_name;
  const lvo_plugin_descriptor* const* plugins;
  uint32_t plugin_count;
} lvo_library_descriptor;

/** The entry point, exported as LVO_PLUGIN_ENTRY_POINT. Returns static storage. */
typedef const lvo_library_descriptor* (*lvo_plugin_library_fn)(void);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* LVO_SDK_ABI_H */
