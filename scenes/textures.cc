#include "scenes/textures.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "scenes/seeds.h"

namespace ffd::scenes {
namespace {

double LatticeValue(int x, int y, std::uint64_t seed) {
  const std::uint64_t h =
      SplitMix64(seed ^ (static_cast<std::uint64_t>(static_cast<std::uint32_t>(x)) << 32) ^
                 static_cast<std::uint32_t>(y));
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

double Smooth(double t) { return t * t * (3 - 2 * t); }

int Mod(int a, int n) { return ((a % n) + n) % n; }

std::uint8_t Byte(double v) {
  return static_cast<std::uint8_t>(std::clamp(std::lround(v * 255.0), 0L, 255L));
}

void Put(TextureImage* img, int x, int y, double r, double g, double b) {
  std::uint8_t* p = &img->rgb[3 * (static_cast<size_t>(y) * img->width + x)];
  p[0] = Byte(r);
  p[1] = Byte(g);
  p[2] = Byte(b);
}

TextureImage Blank(int size) {
  TextureImage img;
  img.width = img.height = size;
  img.rgb.assign(3 * static_cast<size_t>(size) * size, 0);
  return img;
}

}  // namespace

std::string EncodeCustomTexture(const TextureImage& image) {
  std::string bytes(8 + image.rgb.size(), '\0');
  const std::int32_t w = image.width, h = image.height;
  std::memcpy(&bytes[0], &w, 4);
  std::memcpy(&bytes[4], &h, 4);
  std::memcpy(&bytes[8], image.rgb.data(), image.rgb.size());
  return bytes;
}

double TileableNoise(double x, double y, int period, std::uint64_t seed, int octaves) {
  double sum = 0, amplitude = 1, norm = 0;
  for (int o = 0; o < octaves; ++o) {
    const int p = period << o;
    const double fx = x * (1 << o), fy = y * (1 << o);
    const int x0 = static_cast<int>(std::floor(fx)), y0 = static_cast<int>(std::floor(fy));
    const double tx = Smooth(fx - x0), ty = Smooth(fy - y0);
    const std::uint64_t s = seed + 0x51ED27ULL * static_cast<std::uint64_t>(o + 1);
    const double v00 = LatticeValue(Mod(x0, p), Mod(y0, p), s),
                 v10 = LatticeValue(Mod(x0 + 1, p), Mod(y0, p), s);
    const double v01 = LatticeValue(Mod(x0, p), Mod(y0 + 1, p), s),
                 v11 = LatticeValue(Mod(x0 + 1, p), Mod(y0 + 1, p), s);
    sum += amplitude * ((v00 * (1 - tx) + v10 * tx) * (1 - ty) + (v01 * (1 - tx) + v11 * tx) * ty);
    norm += amplitude;
    amplitude *= 0.5;
  }
  return sum / norm;
}

TextureImage GrassTexture(int size, std::uint64_t seed) {
  TextureImage img = Blank(size);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const double u = 8.0 * x / size, v = 8.0 * y / size;
      const double patch = TileableNoise(u * 0.5, v * 0.5, 4, seed, 3);  // large light/dark patches
      const double blades = TileableNoise(u * 4, v * 1, 32, seed + 7, 2);  // fine streaks
      const double dry = TileableNoise(u, v, 8, seed + 13, 3);             // yellowish dry spots
      const double light = 0.55 + 0.35 * patch + 0.35 * (blades - 0.5);
      const double d = std::clamp((dry - 0.62) * 4, 0.0, 1.0);
      Put(&img, x, y, 1.3 * light * (0.26 + 0.22 * d), 1.3 * light * (0.46 + 0.05 * d),
          1.3 * light * (0.14 + 0.02 * d));
    }
  }
  return img;
}

TextureImage BarkTexture(int size, std::uint64_t seed) {
  TextureImage img = Blank(size);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const double u = 8.0 * x / size, v = 8.0 * y / size;
      const double furrow = TileableNoise(u * 2, v * 0.25, 16, seed, 3);
      const double grain = TileableNoise(u * 4, v * 4, 32, seed + 3, 2);
      const double light = 0.55 + 0.6 * (furrow - 0.5) + 0.25 * (grain - 0.5);
      Put(&img, x, y, light * 0.42, light * 0.3, light * 0.2);
    }
  }
  return img;
}

TextureImage ConcreteTexture(int size, std::uint64_t seed) {
  TextureImage img = Blank(size);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const double u = 8.0 * x / size, v = 8.0 * y / size;
      const double stain = TileableNoise(u * 0.5, v * 0.5, 4, seed, 4);
      const double speck = LatticeValue(x, y, seed + 5);
      const double g =
          0.58 + 0.12 * (stain - 0.5) + (speck > 0.97 ? -0.12 : 0) + 0.04 * (speck - 0.5);
      Put(&img, x, y, g, g * 0.99, g * 0.96);
    }
  }
  return img;
}

TextureImage PanelTexture(int size, std::uint64_t seed) {
  TextureImage img = Blank(size);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const double u = 4.0 * x / size, v = 4.0 * y / size;
      const bool seam = (x % (size / 2)) < 2;
      const double n = TileableNoise(u, v, 4, seed, 3);
      const double g = seam ? 0.62 : 0.86 + 0.05 * (n - 0.5);
      Put(&img, x, y, g, g, g * 0.98);
    }
  }
  return img;
}

TextureImage SoilTexture(int size, std::uint64_t seed) {
  TextureImage img = Blank(size);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const double u = 8.0 * x / size, v = 8.0 * y / size;
      const double crumbs = TileableNoise(u * 4, v * 4, 32, seed, 2);
      const double light = 0.6 + 0.6 * (crumbs - 0.5);
      Put(&img, x, y, light * 0.3, light * 0.22, light * 0.15);
    }
  }
  return img;
}

double SpaceNoise(double x, double y, double z, std::uint64_t seed, int octaves) {
  double sum = 0, amplitude = 1, norm = 0;
  for (int o = 0; o < octaves; ++o) {
    const double s = static_cast<double>(1 << o);
    const double fx = x * s, fy = y * s, fz = z * s;
    const int x0 = static_cast<int>(std::floor(fx)), y0 = static_cast<int>(std::floor(fy)),
              z0 = static_cast<int>(std::floor(fz));
    const double tx = Smooth(fx - x0), ty = Smooth(fy - y0), tz = Smooth(fz - z0);
    const std::uint64_t so = seed + 0x9E3779B9ULL * static_cast<std::uint64_t>(o + 1);
    auto at = [&](int i, int j, int k) {
      return LatticeValue(
          i, j, so ^ SplitMix64(static_cast<std::uint64_t>(static_cast<std::uint32_t>(k))));
    };
    double v[2];
    for (int k = 0; k < 2; ++k) {
      const double a = at(x0, y0, z0 + k) * (1 - tx) + at(x0 + 1, y0, z0 + k) * tx;
      const double b = at(x0, y0 + 1, z0 + k) * (1 - tx) + at(x0 + 1, y0 + 1, z0 + k) * tx;
      v[k] = a * (1 - ty) + b * ty;
    }
    sum += amplitude * (v[0] * (1 - tz) + v[1] * tz);
    norm += amplitude;
    amplitude *= 0.5;
  }
  return sum / norm;
}

std::array<double, 3> CubeDirection(int face, int col, int row, int size) {
  const double sc = 2.0 * (col + 0.5) / size - 1, tc = 2.0 * (row + 0.5) / size - 1;
  std::array<double, 3> d{};
  switch (face) {
    case 0:
      d = {1, -tc, -sc};
      break;
    case 1:
      d = {-1, -tc, sc};
      break;
    case 2:
      d = {sc, 1, tc};
      break;
    case 3:
      d = {sc, -1, -tc};
      break;
    case 4:
      d = {sc, -tc, 1};
      break;
    default:
      d = {-sc, -tc, -1};
      break;
  }
  const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  return {d[0] / n, d[1] / n, d[2] / n};
}

namespace {

double SmoothStep(double a, double b, double x) {
  return Smooth(std::clamp((x - a) / (b - a), 0.0, 1.0));
}

std::array<double, 3> Mix(const std::array<double, 3>& a, const std::array<double, 3>& b,
                          double t) {
  return {a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t, a[2] + (b[2] - a[2]) * t};
}

template <typename F>
CubeFaces MakeCube(int size, F colour) {
  CubeFaces faces;
  for (int f = 0; f < 6; ++f) {
    faces[f] = Blank(size);
    for (int row = 0; row < size; ++row) {
      for (int col = 0; col < size; ++col) {
        const std::array<double, 3> c = colour(CubeDirection(f, col, row, size));
        Put(&faces[f], col, row, c[0], c[1], c[2]);
      }
    }
  }
  return faces;
}

}  // namespace

CubeFaces AppleSkinTexture(int size, const AppleSkin& skin, std::uint64_t seed) {
  return MakeCube(size, [&](const std::array<double, 3>& d) {
    const double x = d[0], y = d[1], z = d[2];
    const double phi = std::atan2(y, x);  // around the stem axis
    // Blush: strongest around +x, ragged edge from low-frequency noise.
    const double facing =
        0.5 + 0.5 * x / std::max(1e-6, std::sqrt(x * x + y * y) + 0.3 * std::abs(z));
    const double ragged = SpaceNoise(2.2 * x + 5, 2.2 * y + 5, 2.2 * z + 5, seed, 3);
    const double field = 0.6 * facing + 0.4 * ragged;
    const double t = 1 - skin.blush_cover;
    double blush = SmoothStep(t - 0.12, t + 0.12, field);
    // Streaks: stripes along the meridians (fast in phi, slow in z), inside the blush.
    const double u = (phi / (2 * M_PI) + 0.5) * 24;
    const double stripe = TileableNoise(u, 1.5 * z + 2, 24, seed + 11, 2);
    blush *= 1 - skin.streaks * SmoothStep(0.45, 0.75, stripe) * 0.7 * (1 - blush * 0.3);
    std::array<double, 3> c = Mix(skin.ground, skin.blush, std::clamp(blush, 0.0, 1.0));
    // Darker, deeper red where the blush is strongest (cheek), lighter ground near the shoulder.
    const double tone = 0.9 + 0.2 * SpaceNoise(6 * x, 6 * y, 6 * z, seed + 3, 2);
    for (double& v : c) v *= tone;
    // Lenticels: small light dots.
    const double dots = SpaceNoise(40 * x, 40 * y, 40 * z, seed + 7, 1);
    if (dots > 0.86) c = Mix(c, {0.92, 0.85, 0.55}, 0.5);
    // Stem cavity (+z) russet-green, calyx (-z) darker.
    c = Mix(c, {0.32, 0.3, 0.12}, 0.8 * SmoothStep(0.84, 0.97, z));
    c = Mix(c, {0.25, 0.22, 0.1}, 0.7 * SmoothStep(0.88, 0.98, -z));
    return c;
  });
}

CubeFaces SkyTexture(int size, const std::array<double, 3>& zenith,
                     const std::array<double, 3>& horizon, double cloud_cover, std::uint64_t seed) {
  return MakeCube(size, [&](const std::array<double, 3>& g) {
    // Skybox lookup (s, t, r) = (x, z, -y) of the world direction.
    const double wx = g[0], wy = -g[2], wz = g[1];
    const double up = std::max(0.0, wz);
    std::array<double, 3> c = Mix(horizon, zenith, std::pow(up, 0.6));
    if (wz < 0) c = Mix(horizon, {0.45, 0.5, 0.4}, std::min(1.0, -4 * wz));  // below the horizon
    // Clouds: noise on the sky dome, flattened towards the horizon.
    const double k = 1.0 / (0.25 + up);
    const double n = SpaceNoise(2.5 * wx * k + 10, 2.5 * wy * k + 10, 0.5, seed, 5);
    const double cover = SmoothStep(1 - cloud_cover - 0.1, 1 - cloud_cover + 0.15, n);
    const double shade = 0.82 + 0.18 * SpaceNoise(7 * wx * k, 7 * wy * k, 3.3, seed + 5, 3);
    if (wz > -0.02) c = Mix(c, {0.96 * shade, 0.96 * shade, 0.97 * shade}, cover);
    return c;
  });
}

CubeFaces CanopyTexture(int size, std::uint64_t seed) {
  return MakeCube(size, [&](const std::array<double, 3>& d) {
    // Leaf-sized patches with hard edges: lit leaves, leaves in shade, dark gaps.
    const double leaf = SpaceNoise(30 * d[0], 30 * d[1], 30 * d[2], seed, 2);
    const double lit = SpaceNoise(5 * d[0] + 3, 5 * d[1] + 3, 5 * d[2] + 3, seed + 1, 2);
    std::array<double, 3> c = {0.1, 0.18, 0.07};  // gaps
    const double l = SmoothStep(0.3, 0.55, leaf);
    c = Mix(c, Mix({0.17, 0.3, 0.1}, {0.36, 0.5, 0.18}, SmoothStep(0.35, 0.75, lit)), l);
    return c;
  });
}

TextureImage FoliageTexture(int size, std::uint64_t seed) {
  TextureImage img = Blank(size);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const double u = 8.0 * x / size, v = 8.0 * y / size;
      const double leaf = TileableNoise(2 * u, 2 * v, 16, seed, 2);
      const double lit = TileableNoise(0.5 * u, 0.5 * v, 4, seed + 1, 2);
      std::array<double, 3> c = {0.1, 0.2, 0.07};
      if (leaf > 0.45) c = Mix({0.24, 0.42, 0.12}, {0.52, 0.7, 0.28}, SmoothStep(0.3, 0.75, lit));
      Put(&img, x, y, c[0], c[1], c[2]);
    }
  }
  return img;
}

TextureImage LeafAtlasTexture(int size, int cells, double lightness, std::uint64_t seed) {
  TextureImage img = Blank(size);
  const int cell = size / cells;
  for (int cy = 0; cy < cells; ++cy) {
    for (int cx = 0; cx < cells; ++cx) {
      const double r1 = LatticeValue(cx, cy, seed), r2 = LatticeValue(cx, cy, seed + 1);
      const double r3 = LatticeValue(cx, cy, seed + 2);
      // From dark shaded green to sunlit yellow-green; a few yellowed leaves.
      std::array<double, 3> c = Mix({0.12, 0.24, 0.08}, {0.38, 0.52, 0.2}, r1);
      c = Mix(c, {0.16, 0.3, 0.16}, 0.4 * r2);  // bluish-dark underside tone
      if (r3 > 0.95) c = Mix(c, {0.62, 0.6, 0.18}, 0.7);
      for (int y = 0; y < cell; ++y) {
        for (int x = 0; x < cell; ++x) {
          const double v = (y + 0.5) / cell - 0.5, u = (x + 0.5) / cell;
          const double rib = std::exp(-std::pow(v / 0.06, 2)) * (u < 0.95 ? 1 : 0);
          const double edge = 1 - 0.25 * SmoothStep(0.3, 0.5, std::abs(v));
          const double n = 0.9 + 0.2 * LatticeValue(cx * cell + x, cy * cell + y, seed + 3);
          const double l = lightness * edge * n;
          Put(&img, cx * cell + x, cy * cell + y, l * (c[0] + 0.25 * rib), l * (c[1] + 0.22 * rib),
              l * (c[2] + 0.1 * rib));
        }
      }
    }
  }
  return img;
}

}  // namespace ffd::scenes
