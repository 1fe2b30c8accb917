#include "common/box.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ffd {
namespace {

TEST(BoxTest, SizesAndCentresFollowTheEdgeConvention) {
  const Box b = Box::FromXywh(10, 20, 30, 40);  // COCO's x y w h, at its boundary only
  EXPECT_EQ(b, (Box{10, 20, 40, 60}));
  EXPECT_DOUBLE_EQ(b.Width(), 30);
  EXPECT_DOUBLE_EQ(b.Height(), 40);
  EXPECT_DOUBLE_EQ(b.Area(), 1200);
  EXPECT_DOUBLE_EQ(b.CenterX(), 25);
  EXPECT_DOUBLE_EQ(b.CenterY(), 40);
  // One pixel at (u, v) is the box u, v, u + 1, v + 1: area 1.
  EXPECT_DOUBLE_EQ((Box{7, 5, 8, 6}).Area(), 1);
}

TEST(BoxTest, WideningTheDetectorsFloatBoxIsExact) {
  // The FFD core's float boxes reach the rest of the testbed as doubles; the values must not move,
  // or a float computation redone on them (NMS, letterbox) would differ from the detector's.
  const BoxF f{0.1f, 123.456f, std::nextafter(200.0f, 0.0f), 255.999f};
  const Box d = f.Cast<double>();
  EXPECT_EQ(d.Cast<float>(), f);
  EXPECT_EQ(d.x0, static_cast<double>(0.1f));
  EXPECT_NE(d.x0, 0.1) << "the float value, not the decimal";
  const Detection det{d, 0.5};
  EXPECT_EQ(det.box, d);
}

}  // namespace
}  // namespace ffd
