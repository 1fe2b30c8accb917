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
      Put(&img, x, y, light * (0.26 + 0.22 * d), light * (0.46 + 0.05 * d),
          light * (0.14 + 0.02 * d));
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

}  // namespace ffd::scenes
