// The one definition of how FFD's queries are laid out over the image (STYLE.md rule 12).
//
// The image is cut into a grid of non-overlapping square tiles of `tile_size` pixels, row-major:
//   tile t = ty * grid_width + tx,  its top-left corner at (tx * tile_size, ty * tile_size) px.
// Each tile owns `queries_per_tile` (N_g) consecutive queries:
//   query q = t * queries_per_tile + slot,  slot in [0, N_g).
// The LOR output [B, N_g * d, H_o, W_o] is read as channel = slot * d + j (j in [0, d)), so
// delineation is view [B, N_g, d, H_o, W_o] -> permute [B, H_o, W_o, N_g, d] -> [B, N_q, d].
// Codec, matcher, loss and decode all index queries through this struct.
#ifndef FFD_DETECTOR_QUERY_LAYOUT_H_
#define FFD_DETECTOR_QUERY_LAYOUT_H_

#include <stdexcept>
#include <string>

namespace ffd::detector {

struct QueryLayout {
  int image_width = 320;      // px
  int image_height = 256;     // px
  int tile_size = 32;         // px, square tiles
  int queries_per_tile = 10;  // N_g

  // Throws std::invalid_argument unless the image is a whole number of tiles.
  void Validate() const {
    if (tile_size <= 0 || queries_per_tile <= 0 || image_width <= 0 || image_height <= 0 ||
        image_width % tile_size != 0 || image_height % tile_size != 0) {
      throw std::invalid_argument(
          "QueryLayout: image " + std::to_string(image_width) + "x" + std::to_string(image_height) +
          " must be a positive multiple of " + "tile_size " + std::to_string(tile_size) +
          ", queries_per_tile = " + std::to_string(queries_per_tile));
    }
  }
  int GridWidth() const { return image_width / tile_size; }    // W_o
  int GridHeight() const { return image_height / tile_size; }  // H_o
  int NumTiles() const { return GridWidth() * GridHeight(); }
  int NumQueries() const { return NumTiles() * queries_per_tile; }  // N_q

  int TileIndex(int tx, int ty) const { return ty * GridWidth() + tx; }
  int TileX(int tile) const { return tile % GridWidth(); }
  int TileY(int tile) const { return tile / GridWidth(); }
  float TileOriginX(int tile) const { return static_cast<float>(TileX(tile) * tile_size); }
  float TileOriginY(int tile) const { return static_cast<float>(TileY(tile) * tile_size); }

  // The tile holding pixel point (x, y); points on the far border belong to the last tile; -1 if
  // the point lies outside the image.
  int TileAt(float x, float y) const {
    if (!(x >= 0.f && y >= 0.f && x <= image_width && y <= image_height)) return -1;
    int tx = static_cast<int>(x) / tile_size;
    int ty = static_cast<int>(y) / tile_size;
    if (tx >= GridWidth()) tx = GridWidth() - 1;
    if (ty >= GridHeight()) ty = GridHeight() - 1;
    return TileIndex(tx, ty);
  }

  int QueryIndex(int tile, int slot) const { return tile * queries_per_tile + slot; }
  int TileOfQuery(int query) const { return query / queries_per_tile; }
  int SlotOfQuery(int query) const { return query % queries_per_tile; }
};

}  // namespace ffd::detector

#endif  // FFD_DETECTOR_QUERY_LAYOUT_H_
