// Every plugin the host finds, kind by kind, against the same contract: degenerate inputs
// (empty, all-invalid, one pixel, huge), repeated calls and reset() give a result or a clean
// error — never a crash, never output that breaks the ABI's promises.
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "lvo/errors.hpp"
#include "lvo/graph/param_text.hpp"
#include "lvo/host/plugin_instance.hpp"
#include "lvo/host/plugin_registry.hpp"
#include "lvo/pipeline/pipeline.hpp"
#include "lvo/sdk/eigen.hpp"
#include "lvo/sdk/plugin.hpp"
#include "support/synthetic_scan.hpp"

namespace {

using lvo::host::PluginInfo;

lvo::host::PluginRegistry& registry() {
  static lvo::host::PluginRegistry r = [] {
    lvo::host::PluginRegistry reg;
    reg.load_directories(lvo::host::PluginRegistry::search_dirs({}));
    return reg;
  }();
  return r;
}

std::vector<const PluginInfo*> plugins_of(lvo_plugin_kind kind) {
  std::vector<const PluginInfo*> out;
  for (const PluginInfo* p : registry().all())
    if (p->kind == kind) out.push_back(p);
  return out;
}

/// Default parameters, exactly as the YAML layer would fill them in.
lvo::host::ParamValues defaults(const PluginInfo& p) {
  lvo::host::ParamValues v;
  for (const auto& q : p.params) {
    switch (q.type) {
      case LVO_PARAM_BOOL: v.set_bool(q.name, q.default_number != 0); break;
      case LVO_PARAM_INT: v.set_int(q.name, static_cast<int64_t>(q.default_number)); break;
      case LVO_PARAM_DOUBLE: v.set_double(q.name, q.default_number); break;
      default: v.set_string(q.name, q.default_string); break;
    }
  }
  return v;
}

/// Runs `call`; a recoverable StepFailure or a declared InputError is an acceptable outcome.
template <class F>
bool succeeds_or_fails_cleanly(F&& call, const std::string& what) {
  try {
    call();
    return true;
  } catch (const lvo::StepFailure&) {
    return false;
  } catch (const lvo::InputError&) {
    return false;
  } catch (const lvo::PluginError& e) {
    ADD_FAILURE() << what << ": unexpected plugin error: " << e.what();
    return false;
  }
}

lvo::LidarScan scan_of_size(int h, int w, bool all_invalid = false) {
  lvo::test::SyntheticScanOptions o;
  o.height = h;
  o.width = w;
  lvo::LidarScan s = lvo::test::make_room_scan(o);
  if (all_invalid) {
    std::fill(s.valid.begin(), s.valid.end(), 0);
    std::fill(s.range_m.begin(), s.range_m.end(), 0.f);
    std::fill(s.xyz_m.begin(), s.xyz_m.end(), 0.f);
  }
  return s;
}

struct ProjectedFrame {
  std::vector<uint8_t> image, mask;
  lvo_image_view image_view{}, mask_view{};
  uint64_t id = 0;
  lvo_frame_view frame() const {
    lvo_frame_view f{};
    f.struct_size = sizeof(f);
    f.frame_id = id;
    f.image = image_view;
    f.mask = mask_view;
    return f;
  }
};

/// A U8 textured frame (no projector involved) of the given size.
ProjectedFrame textured_frame(int h, int w, uint64_t id, int shift_px = 0, bool mask_valid = true) {
  ProjectedFrame f;
  f.id = id;
  f.image.resize(static_cast<size_t>(h) * w);
  f.mask.assign(static_cast<size_t>(h) * w, mask_valid ? 255 : 0);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const int x = ((c - shift_px) % w + w) % w;
      const int checker = ((x / 9) + (r / 7)) & 1;
      f.image[static_cast<size_t>(r) * w + c] = static_cast<uint8_t>(40 + 150 * checker + (x * 7 + r * 13) % 50);
    }
  f.image_view = lvo::sdk::make_image_view(f.image.data(), w, h);
  f.mask_view = lvo::sdk::make_image_view(f.mask.data(), w, h);
  return f;
}

std::vector<lvo_correspondence_3d> exact_correspondences(const Eigen::Matrix4d& T_prev_cur, int n, bool collinear = false) {
  std::vector<lvo_correspondence_3d> out;
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d p_cur = collinear ? Eigen::Vector3d(1.0 + i, 2.0 + 2.0 * i, 0.5 + 0.5 * i)
                                      : Eigen::Vector3d(std::sin(i * 1.3) * 10, std::cos(i * 0.7) * 8, std::sin(i * 2.9) * 2);
    const Eigen::Vector3d p_prev = T_prev_cur.topLeftCorner<3, 3>() * p_cur + T_prev_cur.topRightCorner<3, 1>();
    lvo_correspondence_3d c{};
    for (int a = 0; a < 3; ++a) c.p_prev[a] = p_prev[a], c.p_cur[a] = p_cur[a];
    c.weight = 1.0;
    out.push_back(c);
  }
  return out;
}

Eigen::Matrix4d some_motion() {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = Eigen::AngleAxisd(0.05, Eigen::Vector3d(0.2, 0.1, 1).normalized()).toRotationMatrix();
  T.topRightCorner<3, 1>() = Eigen::Vector3d(0.4, -0.1, 0.05);
  return T;
}

}  // namespace

TEST(Contract, EveryKindHasPlugins) {
  for (lvo_plugin_kind k : {LVO_KIND_PROJECTOR, LVO_KIND_FEATURE_FRONTEND, LVO_KIND_OUTLIER_REJECTOR, LVO_KIND_POSE_SOLVER})
    EXPECT_FALSE(plugins_of(k).empty()) << "no " << lvo::host::kind_name(k) << " plugin found";
}

TEST(Contract, EveryParameterIsDocumentedAndItsDefaultIsWithinBounds) {
  for (const PluginInfo* p : registry().all()) {
    EXPECT_FALSE(p->description.empty()) << p->name;
    for (const auto& q : p->params) {
      SCOPED_TRACE(p->name + "." + q.name);
      EXPECT_FALSE(q.doc.empty());
      if (q.type == LVO_PARAM_INT || q.type == LVO_PARAM_DOUBLE) {
        EXPECT_GE(q.default_number, q.min_value);
        EXPECT_LE(q.default_number, q.max_value);
      }
      if (q.type == LVO_PARAM_STRING && !q.choices.empty()) {
        EXPECT_NE(std::find(q.choices.begin(), q.choices.end(), q.default_string), q.choices.end());
      }
    }
  }
}

TEST(Contract, ProjectorsHandleDegenerateScansAndKeepTheScanSize) {
  for (const PluginInfo* p : plugins_of(LVO_KIND_PROJECTOR)) {
    SCOPED_TRACE("projector " + p->name);
    lvo::host::ProjectorInstance projector(*p, defaults(*p));
    for (auto [h, w, invalid] : {std::tuple{64, 1024, false}, {0, 0, false}, {1, 1, false}, {16, 64, true}, {128, 4096, false}}) {
      SCOPED_TRACE(std::to_string(h) + "x" + std::to_string(w) + (invalid ? " all invalid" : ""));
      const lvo::LidarScan scan = scan_of_size(h, w, invalid);
      const lvo_scan_view view = lvo::make_scan_view(scan);
      for (int repeat = 0; repeat < 3; ++repeat) {
        lvo_image_view image{}, mask{};
        if (!succeeds_or_fails_cleanly([&] { projector.project(view, image, mask); }, "project")) continue;
        EXPECT_EQ(image.width, w);
        EXPECT_EQ(image.height, h);
        EXPECT_EQ(mask.width, w);
        EXPECT_EQ(mask.height, h);
        EXPECT_EQ(mask.format, static_cast<lvo_pixel_format>(LVO_PIXEL_U8));
        if (invalid && h * w > 0) {
          const auto* m = static_cast<const uint8_t*>(mask.data);
          for (int i = 0; i < h * w; ++i) ASSERT_EQ(m[i], 0) << "an invalid return is marked usable";
        }
      }
      projector.reset();
    }
  }
}

TEST(Contract, ProjectorsRefuseAMissingChannelWithAMessage) {
  lvo::test::SyntheticScanOptions o;
  o.height = 16;
  o.width = 128;
  o.with_signal = o.with_near_ir = o.with_reflectivity = false;
  const lvo::LidarScan scan = lvo::test::make_room_scan(o);
  const lvo_scan_view view = lvo::make_scan_view(scan);
  for (const PluginInfo* p : plugins_of(LVO_KIND_PROJECTOR)) {
    SCOPED_TRACE("projector " + p->name);
    lvo::host::ProjectorInstance projector(*p, defaults(*p));
    lvo_image_view image{}, mask{};
    try {
      projector.project(view, image, mask);
      EXPECT_EQ(image.width, 128);  // a projector that needs no optional channel (range) may succeed
    } catch (const lvo::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("RNG19_RFL8_SIG16_NIR16"), std::string::npos) << "names the profile: " << e.what();
    }
  }
}

TEST(Contract, FrontendsHandleDegenerateFramesRepeatedCallsAndReset) {
  for (const PluginInfo* p : plugins_of(LVO_KIND_FEATURE_FRONTEND)) {
    SCOPED_TRACE("frontend " + p->name);
    lvo::host::FrontendInstance frontend(*p, defaults(*p));
    uint64_t id = 1;
    for (auto [h, w, valid] : {std::tuple{64, 1024, true}, {0, 0, true}, {1, 1, true}, {64, 1024, false}, {128, 4096, true}, {3, 5, true}}) {
      SCOPED_TRACE(std::to_string(h) + "x" + std::to_string(w) + (valid ? "" : " masked out"));
      ProjectedFrame a = textured_frame(h, w, id++, 0, valid);
      for (int repeat = 0; repeat < 3; ++repeat) {
        ProjectedFrame b = textured_frame(h, w, id++, 3 * (repeat + 1), valid);
        lvo_correspondences_2d_out out{};
        if (succeeds_or_fails_cleanly([&] { frontend.match(a.frame(), b.frame(), nullptr, out); }, "match")) {
          if (!valid) {
            EXPECT_EQ(out.count, 0u) << "matches on masked-out pixels";
          }
          for (uint64_t i = 0; i < out.count; ++i) {
            const lvo_correspondence_2d& c = out.data[i];
            EXPECT_TRUE(c.u_prev >= 0 && c.u_prev <= w && c.v_prev >= 0 && c.v_prev <= h) << c.u_prev << "," << c.v_prev;
            EXPECT_TRUE(c.u_cur >= 0 && c.u_cur <= w && c.v_cur >= 0 && c.v_cur <= h) << c.u_cur << "," << c.v_cur;
          }
        }
        a = std::move(b);
      }
      frontend.reset();
    }
    // A size mismatch is a contract violation: a clean PluginError, not a crash.
    ProjectedFrame small = textured_frame(16, 64, id++), big = textured_frame(32, 64, id++);
    lvo_correspondences_2d_out out{};
    try {
      frontend.match(small.frame(), big.frame(), nullptr, out);
    } catch (const std::exception&) {
    }
  }
}

TEST(Contract, RejectorsKeepExactCorrespondencesAndHandleTinyInputs) {
  for (const PluginInfo* p : plugins_of(LVO_KIND_OUTLIER_REJECTOR)) {
    SCOPED_TRACE("rejector " + p->name);
    lvo::host::RejectorInstance rejector(*p, defaults(*p));
    for (int n : {0, 1, 2, 3, 100, 100}) {
      const auto corr = exact_correspondences(some_motion(), n);
      lvo_reject_input in{sizeof(lvo_reject_input), corr.data(), corr.size(), nullptr};
      lvo_inliers_out out{};
      if (!succeeds_or_fails_cleanly([&] { rejector.reject(in, out); }, "reject")) continue;
      for (uint64_t i = 0; i < out.count; ++i) {
        ASSERT_LT(out.indices[i], corr.size());
        if (i) {
          ASSERT_LT(out.indices[i - 1], out.indices[i]) << "indices ascending";
        }
      }
      if (n == 100) {
        EXPECT_EQ(out.count, 100u) << "exact correspondences are all inliers";
      }
    }
    rejector.reset();
  }
}

TEST(Contract, SolversRecoverExactMotionAndRefuseDegenerateInput) {
  for (const PluginInfo* p : plugins_of(LVO_KIND_POSE_SOLVER)) {
    SCOPED_TRACE("solver " + p->name);
    lvo::host::SolverInstance solver(*p, defaults(*p));
    for (int repeat = 0; repeat < 2; ++repeat) {
      const auto corr = exact_correspondences(some_motion(), 50);
      lvo_solve_input in{};
      in.struct_size = sizeof(in);
      in.correspondences = corr.data();
      in.count = corr.size();
      lvo_pose_out out{};
      solver.solve(in, out);
      EXPECT_LT((lvo::sdk::to_matrix(out.T_prev_cur) - some_motion()).norm(), 1e-6);
    }
    for (auto [n, collinear] : {std::pair{0, false}, {2, false}, {20, true}}) {
      const auto corr = exact_correspondences(some_motion(), n, collinear);
      lvo_solve_input in{};
      in.struct_size = sizeof(in);
      in.correspondences = corr.data();
      in.count = corr.size();
      lvo_pose_out out{};
      EXPECT_THROW(solver.solve(in, out), lvo::StepFailure) << n << (collinear ? " collinear" : "") << " points must be refused";
    }
    solver.reset();
  }
}
