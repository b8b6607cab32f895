// Orientation sectors (paper section 6.1: one robot model per angular sector).
//
// With N sectors (a power of two, 1 to 256) of width w = 2*pi/N, sector s covers the CLOSED
// interval [(s - 1/2)*w, (s + 1/2)*w] of headings (modulo 2*pi): heading 0 is the centre of
// sector 0, and a boundary heading belongs to both neighbours. Sector N-1 and sector 0 are
// neighbours (the orientation axis wraps around).
#pragma once

#include <string_view>

#include "mvnplan/core/angle.hpp"

namespace mvnplan::geometry {

inline constexpr int kMaxSectors = 256;

/// Throws InputError("command line", "sectors", ...) unless 1 <= n <= 256 and n is a power
/// of two.
void check_sector_count(int n);
/// log2(n) for a valid sector count.
[[nodiscard]] int sector_bits(int n);
/// The sector whose centre is nearest to theta (any finite angle, taken modulo 2*pi); a
/// heading exactly on a boundary goes to the counter-clockwise sector. Throws InputError on
/// a bad n or a non-finite theta.
[[nodiscard]] int sector_of(double theta, int n);
/// (s - 1/2)*2*pi/n, not wrapped: sector_lo(0, n) = -pi/n.
[[nodiscard]] double sector_lo(int s, int n);
/// (s + 1/2)*2*pi/n, not wrapped.
[[nodiscard]] double sector_hi(int s, int n);
/// s*2*pi/n (mvnplan::sector_center, checked).
[[nodiscard]] double sector_center(int s, int n);
/// theta wrapped to (-pi, pi].
using mvnplan::wrap_angle;

}  // namespace mvnplan::geometry
