// The testbed's one pixel box and detection (ARCHITECTURE.md): scenes/ labels with it, every
// detector returns it, the controller consumes it and eval/ scores it, so no module converts.
// Continuous image coordinates x0 y0 x1 y1 with x1 >= x0 and y1 >= y0, row 0 at the top; pixel
// column u covers [u, u + 1). COCO's x y w h appears only at the COCO files' boundary.
#pragma once

namespace ffd {

// T is double everywhere but inside the FFD core, whose tensors and box codec are float
// (BoxF); Cast widens exactly.
template <class T>
struct BasicBox {
  T x0 = 0, y0 = 0, x1 = 0, y1 = 0;

  T Width() const { return x1 - x0; }
  T Height() const { return y1 - y0; }
  T CenterX() const { return T(0.5) * (x0 + x1); }
  T CenterY() const { return T(0.5) * (y0 + y1); }
  T Area() const { return Width() * Height(); }
  static BasicBox FromXywh(T x, T y, T w, T h) { return {x, y, x + w, y + h}; }
  template <class U>
  BasicBox<U> Cast() const {
    return {static_cast<U>(x0), static_cast<U>(y0), static_cast<U>(x1), static_cast<U>(y1)};
  }
  bool operator==(const BasicBox& o) const {
    return x0 == o.x0 && y0 == o.y0 && x1 == o.x1 && y1 == o.y1;
  }
  bool operator!=(const BasicBox& o) const { return !(*this == o); }
};

using Box = BasicBox<double>;
using BoxF = BasicBox<float>;

// One detection: a box and its confidence in [0, 1].
struct Detection {
  Box box;
  double score = 0;
};

}  // namespace ffd
