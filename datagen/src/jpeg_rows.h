// Baseline JPEG in independently coded rows of MCUs (restart markers), for image_codec.cc.
// Private to datagen.
#pragma once

#include <cstdint>
#include <vector>

#include "spatialcot/core/image.h"

namespace spatialcot::datagen::internal {

/// The pixel height of a row of MCUs at this quality (16: 4:2:0 up to quality 90, else 8) and
/// the number of rows of an image.
int JpegMcuHeight(int quality);
int JpegMcuRows(int height, int quality);
/// Everything before the entropy-coded data: SOI, JFIF, the quantization tables, SOF0, the
/// Huffman tables, DRI (one MCU row per interval), SOS.
std::vector<uint8_t> JpegHeader(int width, int height, int quality);
/// Row `mcu_row` of MCUs coded from zero DC predictions, byte-aligned (padded with ones).
void JpegMcuRow(const ImageRgb8& image, int quality, int mcu_row, std::vector<uint8_t>& out);
/// The file: the header, the rows with RST0..RST7 in turn between them, EOI.
std::vector<uint8_t> JpegAssemble(const std::vector<uint8_t>& header,
                                  const std::vector<std::vector<uint8_t>>& rows);

}  // namespace spatialcot::datagen::internal
