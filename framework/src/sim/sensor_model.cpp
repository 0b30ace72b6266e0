#include "lvo/sim/sensor_model.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <thread>

#include <Eigen/Geometry>

#include "lvo/ouster/packet_encoder.hpp"

namespace lvo::sim {

namespace {

/// The person carrying the sensor, in the os_sensor frame (x forward, z up): torso and head
/// behind it, the sensor held a little in front of the face.
std::vector<Primitive> make_operator_body() {
  return {make_cylinder({-0.45, 0.0}, 0.22, -1.55, -0.32, 0),
          make_ellipsoid({-0.42, 0.0, -0.12}, {0.1, 0.09, 0.13}, 0)};
}
// Clothes and skin at 865 nm.
constexpr SurfaceSample kOperatorSurface{0.25};

}  // namespace

SensorModel::SensorModel(std::shared_ptr<const SensorInfo> sensor, const Scene& scene, const Trajectory& trajectory,
                         const SensorModelOptions& options, uint64_t seed)
    : sensor_(std::move(sensor)),
      scene_(scene),
      trajectory_(trajectory),
      options_(options),
      seed_(seed),
      format_(ouster::make_packet_format(*sensor_)) {
  const int H = sensor_->pixels_per_column, W = sensor_->columns_per_frame;
  // The reader's own look-up table: p = r * d + o with r the reported range. The beam leaves
  // its origin o + n * d (n = the beam-origin offset the SDK subtracts), so a hit at distance s
  // from there is reported as r = s + n and read back exactly at the hit point.
  const ouster::XyzLut lut = ouster::make_xyz_lut(*sensor_);
  const auto& b = sensor_->beam_to_lidar_transform;
  const double n_mm = b[11] == 0.0 ? b[3] : std::hypot(b[3], b[11]);
  beam_offset_m_ = n_mm * 0.001;
  const auto n = static_cast<std::size_t>(H) * static_cast<std::size_t>(W);
  origin_sensor_m_.resize(n);
  direction_sensor_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector3d d(lut.direction[3 * k], lut.direction[3 * k + 1], lut.direction[3 * k + 2]);
    const Eigen::Vector3d o(lut.offset_m[3 * k], lut.offset_m[3 * k + 1], lut.offset_m[3 * k + 2]);
    direction_sensor_[k] = d;
    origin_sensor_m_[k] = o + beam_offset_m_ * d;
  }
  // A pixel sees about one column by one beam spacing: the larger of the two sets the footprint.
  const auto [lo, hi] = std::minmax_element(sensor_->beam_altitude_angles_deg.begin(), sensor_->beam_altitude_angles_deg.end());
  beam_spacing_rad_ = H > 1 ? (*hi - *lo) * M_PI / 180.0 / (H - 1) : 0.0;
  column_angle_rad_ = 2 * M_PI / W;
  pixel_angle_rad_ = std::max(column_angle_rad_, beam_spacing_rad_);
  dark_count_photons_.resize(static_cast<std::size_t>(H));
  for (int i = 0; i < H; ++i)
    dark_count_photons_[i] = options_.nir_dark_count_max_photons * unit_from_hash(hash_keys({seed_, 0xDA4C, uint64_t(i)}));
  if (trajectory_.handheld && options_.operator_body) operator_body_ = make_operator_body();
}

uint64_t SensorModel::column_timestamp_ns(uint64_t k, int m) const {
  const double column_ns = 1e9 / (sensor_->frame_rate_hz * sensor_->columns_per_frame);
  const double index = static_cast<double>(k) * sensor_->columns_per_frame + m;
  return options_.start_timestamp_ns + static_cast<uint64_t>(std::llround(index * column_ns));
}

double SensorModel::trajectory_time_s(uint64_t timestamp_ns) const {
  return static_cast<double>(static_cast<int64_t>(timestamp_ns - options_.start_timestamp_ns)) * 1e-9;
}

Eigen::Isometry3d SensorModel::T_world_sensor(uint64_t timestamp_ns) const {
  return trajectory_.T_world_sensor(trajectory_time_s(timestamp_ns));
}

double SensorModel::ambient_along(const Ray& ray, RayScratch& scratch) const {
  SurfaceHit hit;
  if (!scene_.intersect(ray, 1e-4, options_.trace_limit_m, hit, scratch)) return sky_photons(scene_.illumination, ray.dir);
  SurfacePoint point;
  point.position = ray.origin + hit.t * ray.dir;
  point.normal = hit.normal;
  const double cos_incidence = std::abs(hit.normal.dot(ray.dir));
  const double footprint_m = hit.t * pixel_angle_rad_ / std::sqrt(std::max(cos_incidence, 0.05));
  return ambient_photons(scene_, point, scene_.shade(ray, hit, footprint_m), scratch);
}

double SensorModel::pixel_ambient(double first, const Ray& beam, const Eigen::Vector3d& up, uint64_t key,
                                  RayScratch& scratch) const {
  const int rays = std::max(1, options_.ambient_rays);
  if (rays == 1) return first;
  // Jitter in azimuth about the sensor's up axis and in elevation about the horizontal axis
  // across the beam, within half a column and half a beam spacing.
  const Eigen::Vector3d across = up.cross(beam.dir).normalized();
  KeyedRng jitter(key ^ 0xA3B1);
  double sum = first;
  for (int j = 1; j < rays; ++j) {
    const double da = (jitter.uniform() - 0.5) * column_angle_rad_, de = (jitter.uniform() - 0.5) * beam_spacing_rad_;
    const Eigen::Vector3d dir = Eigen::AngleAxisd(da, up) * (Eigen::AngleAxisd(de, across) * beam.dir);
    sum += ambient_along(Ray{beam.origin, dir.normalized()}, scratch);
  }
  return sum / rays;
}

SensorModel::BeamResult SensorModel::measure_beam(uint64_t k, int m, int i, const Eigen::Isometry3d& T_ws,
                                                  RayScratch& scratch) const {
  const int W = sensor_->columns_per_frame;
  const std::size_t px = static_cast<std::size_t>(i) * static_cast<std::size_t>(W) + static_cast<std::size_t>(m);
  const uint64_t key = hash_keys({seed_, k, static_cast<uint64_t>(m), static_cast<uint64_t>(i)});
  KeyedRng rng(key ^ 0x9E37);
  KeyedRng* noise = options_.noise ? &rng : nullptr;
  const double dark = options_.noise ? dark_count_photons_[i] : 0.0;
  const Ray ray{T_ws * origin_sensor_m_[px], T_ws.linear() * direction_sensor_[px]};
  const Eigen::Vector3d up = T_ws.linear().col(2);
  BeamResult out;

  // The operator's body is rigid with the sensor: intersect it in the sensor frame.
  double t_limit = options_.trace_limit_m;
  SurfaceHit hit;
  for (const Primitive& part : operator_body_)
    if (intersect(part, Ray{origin_sensor_m_[px], direction_sensor_[px]}, 0.0, t_limit, hit)) {
      t_limit = hit.t;
      out.on_operator = true;
    }
  if (scene_.intersect(ray, 1e-4, t_limit, hit, scratch)) {
    out.on_operator = false;
  } else if (out.on_operator) {
    hit.normal = T_ws.linear() * hit.normal;
  } else {  // nothing: sky (or beyond the scene)
    const double sky = pixel_ambient(sky_photons(scene_.illumination, ray.dir), ray, up, key, scratch);
    out.pixel = measure_no_surface(sky, dark, options_.radiometry, noise);
    return out;
  }
  SurfacePoint point;
  point.position = ray.origin + hit.t * ray.dir;
  point.normal = hit.normal;
  const double range_m = hit.t + beam_offset_m_;
  const double cos_incidence = std::abs(point.normal.dot(ray.dir));
  // The pixel's footprint on the surface (area-equivalent: stretched by 1/sqrt(cos)).
  const double footprint_m = hit.t * pixel_angle_rad_ / std::sqrt(std::max(cos_incidence, 0.05));
  const SurfaceSample surface = out.on_operator ? kOperatorSurface : scene_.shade(ray, hit, footprint_m);
  double ambient = ambient_photons(scene_, point, surface, scratch);
  if (!out.on_operator) ambient = pixel_ambient(ambient, ray, up, key, scratch);
  out.pixel = measure_surface(range_m, cos_incidence, surface, ambient, dark, options_.radiometry, noise);
  out.true_range_m = static_cast<float>(range_m);
  return out;
}

void SensorModel::simulate_columns(uint64_t k, int m_begin, int m_end, ouster::RawFrame& f, FrameTruth* truth) const {
  const int H = sensor_->pixels_per_column, W = sensor_->columns_per_frame;
  RayScratch scratch = scene_.make_scratch();
  const uint64_t valid_status = ouster::valid_column_status(format_);
  for (int m = m_begin; m < m_end; ++m) {
    const auto um = static_cast<std::size_t>(m);
    f.timestamp_ns[um] = column_timestamp_ns(k, m);
    f.measurement_id[um] = static_cast<uint16_t>(m);
    f.received[um] = 1;
    if (format_.encoder_count.present()) f.encoder_count[um] = static_cast<uint64_t>(m) * 90112u / static_cast<uint64_t>(W);
    if (!sensor_->in_column_window(m)) continue;  // the sensor sends these with status 0, zeros
    f.status[um] = valid_status;
    // Every column from the pose at its own firing time: this is the motion distortion.
    const Eigen::Isometry3d T_ws =
        T_world_sensor(options_.motion_during_sweep ? f.timestamp_ns[um] : column_timestamp_ns(k, 0));
    for (int i = 0; i < H; ++i) {
      const BeamResult b = measure_beam(k, m, i, T_ws, scratch);
      const std::size_t px = static_cast<std::size_t>(i) * static_cast<std::size_t>(W) + um;
      f.range_mm[px] = b.pixel.range_mm;
      if (!f.signal.empty()) f.signal[px] = b.pixel.signal;
      if (!f.reflectivity.empty()) f.reflectivity[px] = b.pixel.reflectivity;
      if (!f.near_ir.empty()) f.near_ir[px] = b.pixel.near_ir;
      if (truth) {
        truth->range_m[px] = b.true_range_m;
        truth->operator_hit[px] = b.on_operator ? 1 : 0;
      }
    }
  }
}

ouster::RawFrame SensorModel::simulate_frame(uint64_t k, FrameTruth* truth) const {
  const int H = sensor_->pixels_per_column, W = sensor_->columns_per_frame;
  ouster::RawFrame frame;
  const ouster::BitField& frame_field = format_.header_kind == ouster::PacketHeaderKind::None ? format_.column_frame_id
                                                                                       : format_.packet_frame_id;
  const uint64_t frame_mask = frame_field.width_bits >= 32 ? 0xFFFFFFFFull : (1ull << frame_field.width_bits) - 1;
  frame.reset(H, W, sensor_->udp_profile, static_cast<uint32_t>(k & frame_mask));
  if (truth) {
    truth->range_m.assign(frame.range_mm.size(), 0.0f);
    truth->operator_hit.assign(frame.range_mm.size(), 0);
  }
  // Columns are independent: split them over the threads (randomness is keyed per pixel).
  const int threads = std::clamp(options_.threads, 1, 16);
  std::vector<std::thread> workers;
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(threads));
  const int chunk = (W + threads - 1) / threads;
  for (int t = 1; t < threads; ++t) {
    const int m0 = std::min(W, t * chunk), m1 = std::min(W, (t + 1) * chunk);
    workers.emplace_back([&, t, m0, m1] {
      try {
        simulate_columns(k, m0, m1, frame, truth);
      } catch (...) {
        errors[static_cast<std::size_t>(t)] = std::current_exception();  // rethrown on the caller's thread
      }
    });
  }
  try {
    simulate_columns(k, 0, std::min(W, chunk), frame, truth);
  } catch (...) {
    errors[0] = std::current_exception();
  }
  for (std::thread& w : workers) w.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
  ouster::quantize_to_format(frame, format_);
  return frame;
}

}  // namespace lvo::sim
