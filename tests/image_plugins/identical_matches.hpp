#pragma once
// Bit-for-bit comparison of two frontends' matches: prepare() and the frame caches change where
// the work is done, never a number.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pixel_match.hpp"

namespace lvo::test {

inline void expect_identical(const std::vector<lvo::image::PixelMatch>& a, const std::vector<lvo::image::PixelMatch>& b,
                             const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].prev.x, b[i].prev.x) << what << " match " << i;
    ASSERT_EQ(a[i].prev.y, b[i].prev.y) << what << " match " << i;
    ASSERT_EQ(a[i].cur.x, b[i].cur.x) << what << " match " << i;
    ASSERT_EQ(a[i].cur.y, b[i].cur.y) << what << " match " << i;
    ASSERT_EQ(a[i].score, b[i].score) << what << " match " << i;
  }
}

}  // namespace lvo::test
