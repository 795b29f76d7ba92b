#include "rgbd_people_tracking/detection/voxel_filter.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <tuple>
#include <type_traits>
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define RGBD_PT_AVX2_PATH 1
#endif

namespace rgbd_people_tracking
{
namespace
{
using detail::VoxelSum;

// Voxel coordinates are packed in 21 bits each: +-2^20 voxels is +-63 km at 6 cm.
constexpr float kMaxVoxelCoordinate = float(1 << 20) - 1.0f;
constexpr std::uint64_t kEmptyKey = ~std::uint64_t(0);
// The depth image pass sums a row's millimetre depths in 32 bits: at most 8192 x 65535 < 2^31.
constexpr int kMaxDepthImageWidth = 8192;

inline int floorToInt(float v)
{
  const int i = static_cast<int>(v);
  return i - (v < static_cast<float>(i));
}

inline std::uint64_t packKey(int ix, int iy, int iz)
{
  constexpr int kOffset = 1 << 20;
  return (std::uint64_t(std::uint32_t(ix + kOffset)) << 42) | (std::uint64_t(std::uint32_t(iy + kOffset)) << 21) |
         std::uint64_t(std::uint32_t(iz + kOffset));
}

inline void addTo(VoxelSum& v, float x, float y, float z, std::uint32_t r, std::uint32_t g, std::uint32_t b,
                  std::uint32_t n)
{
  v.x += x;
  v.y += y;
  v.z += z;
  v.r += r;
  v.g += g;
  v.b += b;
  v.n += n;
}

inline std::size_t hashSlot(std::uint64_t key, int bits)
{
  return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> (64 - bits));
}

// Voxel index of each occupied voxel key: open addressing with linear probing, grown (and
// rebuilt) when half full. Its slot arrays are the filter's reusable scratch space.
class VoxelTable
{
public:
  VoxelTable(std::vector<std::uint64_t>& keys, std::vector<std::int32_t>& slots, std::vector<VoxelSum>& voxels)
      : keys_(keys), slots_(slots), voxels_(voxels)
  {
    bits_ = 14;
    while ((std::size_t(1) << bits_) < keys_.size())
      ++bits_;
    if (keys_.size() != (std::size_t(1) << bits_))
    {
      keys_.assign(std::size_t(1) << bits_, kEmptyKey);
      slots_.assign(std::size_t(1) << bits_, -1);
    }
    else
    {
      std::fill(keys_.begin(), keys_.end(), kEmptyKey);
    }
  }

  // Out of line: the hot loop of filter() stays small enough to keep its sums in registers.
  __attribute__((noinline)) std::int32_t find(std::uint64_t key)
  {
    if (voxels_.size() * 2 >= keys_.size())
      grow();
    const std::size_t mask = keys_.size() - 1;
    std::size_t slot = hashSlot(key, bits_);
    while (keys_[slot] != kEmptyKey)
    {
      if (keys_[slot] == key)
        return slots_[slot];
      slot = (slot + 1) & mask;
    }
    keys_[slot] = key;
    slots_[slot] = static_cast<std::int32_t>(voxels_.size());
    voxels_.emplace_back();
    return slots_[slot];
  }

private:
  void grow()
  {
    ++bits_;
    std::vector<std::uint64_t> old_keys(std::size_t(1) << bits_, kEmptyKey);
    std::vector<std::int32_t> old_slots(std::size_t(1) << bits_, -1);
    old_keys.swap(keys_);
    old_slots.swap(slots_);
    const std::size_t mask = keys_.size() - 1;
    for (std::size_t s = 0; s < old_keys.size(); ++s)
    {
      if (old_keys[s] == kEmptyKey)
        continue;
      std::size_t slot = hashSlot(old_keys[s], bits_);
      while (keys_[slot] != kEmptyKey)
        slot = (slot + 1) & mask;
      keys_[slot] = old_keys[s];
      slots_[slot] = old_slots[s];
    }
  }

  std::vector<std::uint64_t>& keys_;
  std::vector<std::int32_t>& slots_;
  std::vector<VoxelSum>& voxels_;
  int bits_ = 14;
};

// One row of an organized cloud (or the whole of an unorganized one), as accumulate() reads it.
struct CloudRow
{
  const PointT* points;
  float z(std::size_t u) const { return points[u].z; }
  float x(std::size_t u) const { return points[u].x; }
  float y(std::size_t u) const { return points[u].y; }
  void addColour(std::size_t u, std::uint32_t& r, std::uint32_t& g, std::uint32_t& b) const
  {
    r += points[u].r;
    g += points[u].g;
    b += points[u].b;
  }
};

inline bool hasDepth(std::uint16_t d)
{
  return d != 0;
}
// A float depth without a point (NaN, inf) fails the depth range test instead.
inline bool hasDepth(float)
{
  return true;
}
inline float toMetres(std::uint16_t d)
{
  return d * 0.001f;
}
inline float toMetres(float d)
{
  return d;
}
}  // namespace

namespace detail
{
// depth_image_proc's constants, in its types, so that every point is the very float it computes:
// x = (u - center_x) * depth * constant_x, y likewise, z = depth * 0.001f (mm) or depth (m).
struct DepthImageConstants
{
  float center_x, center_y, constant_x, constant_y;
  double unit;  // metres per depth unit, as the float depth_image_proc scales z by
  float inv_voxel, min_depth, max_depth;
};
}  // namespace detail

namespace
{
// The voxel keys of pixels [begin, end) of one depth image row (kEmptyKey without a point), one at
// a time: the reference the AVX2 version follows operation for operation, and the row's tail.
template <class Depth>
void rowKeysScalar(const Depth* depth, std::size_t begin, std::size_t end, const detail::DepthImageConstants& k,
                   float v_minus_center_y, std::uint64_t* keys)
{
  for (std::size_t u = begin; u < end; ++u)
  {
    const Depth d = depth[u];
    const float z = toMetres(d);
    const float fx = (float(int(u)) - k.center_x) * d * k.constant_x * k.inv_voxel;
    const float fy = v_minus_center_y * d * k.constant_y * k.inv_voxel;
    const float fz = z * k.inv_voxel;
    // NaN fails every comparison, so this also drops points without depth.
    const bool inside = hasDepth(d) && z >= k.min_depth && z <= k.max_depth && std::fabs(fx) < kMaxVoxelCoordinate &&
                        std::fabs(fy) < kMaxVoxelCoordinate && std::fabs(fz) < kMaxVoxelCoordinate;
    keys[u] = inside ? packKey(floorToInt(fx), floorToInt(fy), floorToInt(fz)) : kEmptyKey;
  }
}

// The prefix sums of a depth image row's depths, u times them and points over pixels [begin, end)
// (prefix[u] sums the pixels before u; pixels without a point add nothing), from those at `begin`
// on: the reference the AVX2 version follows, and the row's tail.
template <class Depth, class DepthSum, class MomentSum>
void depthPrefixSumsScalar(const Depth* depth, const std::uint64_t* keys, std::size_t begin, std::size_t end,
                           DepthSum* prefix_d, MomentSum* prefix_ud, std::int32_t* prefix_n)
{
  DepthSum sum_d = prefix_d[begin];
  MomentSum sum_ud = prefix_ud[begin];
  std::int32_t sum_n = prefix_n[begin];
  for (std::size_t u = begin; u < end; ++u)
  {
    const bool has_point = keys[u] != kEmptyKey;
    const DepthSum d = has_point ? DepthSum(depth[u]) : DepthSum(0);  // a float depth without a point is NaN
    sum_d += d;
    sum_ud += MomentSum(DepthSum(u) * d);  // (in millimetres at most 8191 x 65535 < 2^31)
    sum_n += std::int32_t(has_point);
    prefix_d[u + 1] = sum_d;
    prefix_ud[u + 1] = sum_ud;
    prefix_n[u + 1] = sum_n;
  }
}

// The prefix sums of a row's blue, green and red over pixels [begin, end) (pixels without a point
// add nothing), pixel u's colour `stride` bytes after pixel u - 1's, from those at `begin` on: the
// reference the AVX2 version follows, and the row's tail.
void colourPrefixSumsScalar(const unsigned char* colour, std::size_t stride, const std::uint64_t* keys,
                            std::size_t begin, std::size_t end, detail::ColourPrefixSums& prefix)
{
  std::int32_t* const blue = prefix.blue.data();
  std::int32_t* const green = prefix.green.data();
  std::int32_t* const red = prefix.red.data();
  for (std::size_t u = begin; u < end; ++u)
  {
    const bool has_point = keys[u] != kEmptyKey;
    const unsigned char* c = colour + stride * u;
    blue[u + 1] = blue[u] + (has_point ? c[0] : 0);
    green[u + 1] = green[u] + (has_point ? c[1] : 0);
    red[u + 1] = red[u] + (has_point ? c[2] : 0);
  }
}

// The runs of pixels [begin, end) of a row, continuing the `n_runs` before `begin`: a run starts at
// each pixel with a point whose voxel is not its left neighbour's (keys[-1] has no point) and ends
// where the next one starts. Each pixel writes its position into the slot of the next run's start,
// which becomes a run only where one starts (no branch: runs are often a few pixels long, so a
// branch would mispredict at nearly every one), and its run (the last one started, -1 before the
// first) into run_of. Returns the runs so far: the reference the AVX2 version follows, and the
// row's tail.
std::int32_t rowRunsScalar(const std::uint64_t* keys, std::size_t begin, std::size_t end, std::int32_t n_runs,
                           std::int32_t* starts, std::int32_t* run_of)
{
  for (std::size_t u = begin; u < end; ++u)
  {
    const std::uint64_t key = keys[u];
    starts[n_runs] = std::int32_t(u);
    n_runs += std::int32_t((key != kEmptyKey) & (key != keys[u - 1]));  // &, not &&: no branch
    run_of[u] = n_runs - 1;
  }
  return n_runs;
}

#ifdef RGBD_PT_AVX2_PATH
__attribute__((target("avx2"))) inline __m256 depthsAsFloatsAvx2(const std::uint16_t* d)
{
  return _mm256_cvtepi32_ps(_mm256_cvtepu16_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(d))));
}
__attribute__((target("avx2"))) inline __m256 depthsAsFloatsAvx2(const float* d)
{
  return _mm256_loadu_ps(d);
}

__attribute__((target("avx2"))) inline __m256 absBelowAvx2(__m256 v, __m256 limit)
{
  return _mm256_cmp_ps(_mm256_and_ps(v, _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff))), limit, _CMP_LT_OQ);
}

// Eight pixels at a time: the same float operations in the same order as rowKeysScalar (whose
// floor it takes in one instruction: the same for the cells kept, all well within int range).
// Returns how many pixels it did: the rest are rowKeysScalar's, called from code without AVX
// (from here GCC calls it without clearing the upper halves of the AVX registers, which slows
// down the SSE code that follows).
template <class Depth>
__attribute__((target("avx2"))) std::size_t rowKeysAvx2(const Depth* depth, std::size_t width,
                                                        const detail::DepthImageConstants& k, float v_minus_center_y,
                                                        std::uint64_t* keys)
{
  const __m256 center_x = _mm256_set1_ps(k.center_x), constant_x = _mm256_set1_ps(k.constant_x);
  const __m256 y_factor = _mm256_set1_ps(v_minus_center_y), constant_y = _mm256_set1_ps(k.constant_y);
  const __m256 inv = _mm256_set1_ps(k.inv_voxel), min_depth = _mm256_set1_ps(k.min_depth);
  const __m256 max_depth = _mm256_set1_ps(k.max_depth), max_cell = _mm256_set1_ps(kMaxVoxelCoordinate);
  const __m256 metres = _mm256_set1_ps(0.001f);
  const __m256i offset = _mm256_set1_epi32(1 << 20);  // packKey's
  __m256 u8 = _mm256_setr_ps(0.0f, 1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f, 7.0f);
  std::size_t u = 0;
  for (; u + 8 <= width; u += 8, u8 = _mm256_add_ps(u8, _mm256_set1_ps(8.0f)))
  {
    const __m256 d = depthsAsFloatsAvx2(depth + u);
    const bool millimetres = std::is_same<Depth, std::uint16_t>::value;
    const __m256 z = millimetres ? _mm256_mul_ps(d, metres) : d;
    const __m256 fx = _mm256_mul_ps(_mm256_mul_ps(_mm256_mul_ps(_mm256_sub_ps(u8, center_x), d), constant_x), inv);
    const __m256 fy = _mm256_mul_ps(_mm256_mul_ps(_mm256_mul_ps(y_factor, d), constant_y), inv);
    const __m256 fz = _mm256_mul_ps(z, inv);
    const __m256 has_depth =
        millimetres ? _mm256_cmp_ps(d, _mm256_setzero_ps(), _CMP_NEQ_OQ) : _mm256_castsi256_ps(_mm256_set1_epi32(-1));
    const __m256 in_range =
        _mm256_and_ps(_mm256_cmp_ps(z, min_depth, _CMP_GE_OQ), _mm256_cmp_ps(z, max_depth, _CMP_LE_OQ));
    const __m256 inside =
        _mm256_and_ps(_mm256_and_ps(has_depth, in_range),
                      _mm256_and_ps(absBelowAvx2(fx, max_cell),
                                    _mm256_and_ps(absBelowAvx2(fy, max_cell), absBelowAvx2(fz, max_cell))));
    const __m256i ix = _mm256_add_epi32(_mm256_cvtps_epi32(_mm256_floor_ps(fx)), offset);
    const __m256i iy = _mm256_add_epi32(_mm256_cvtps_epi32(_mm256_floor_ps(fy)), offset);
    const __m256i iz = _mm256_add_epi32(_mm256_cvtps_epi32(_mm256_floor_ps(fz)), offset);
    const __m256i outside = _mm256_xor_si256(_mm256_castps_si256(inside), _mm256_set1_epi32(-1));
    // packKey's low and high 32 bits, kEmptyKey outside.
    const __m256i low = _mm256_or_si256(_mm256_or_si256(_mm256_slli_epi32(iy, 21), iz), outside);
    const __m256i high =
        _mm256_or_si256(_mm256_or_si256(_mm256_slli_epi32(ix, 10), _mm256_srli_epi32(iy, 11)), outside);
    // Interleaved within each 128-bit lane (keys 0 1 4 5 and 2 3 6 7), then put in order.
    const __m256i keys_0145 = _mm256_unpacklo_epi32(low, high), keys_2367 = _mm256_unpackhi_epi32(low, high);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(keys + u), _mm256_permute2x128_si256(keys_0145, keys_2367, 0x20));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(keys + u + 4),
                        _mm256_permute2x128_si256(keys_0145, keys_2367, 0x31));
  }
  return u;
}

// The inclusive prefix sums of eight int32 lanes, plus `carry` (all lanes alike).
__attribute__((target("avx2"))) inline __m256i prefixSum8Avx2(__m256i v, __m256i carry)
{
  v = _mm256_add_epi32(v, _mm256_slli_si256(v, 4));  // within each 128-bit half
  v = _mm256_add_epi32(v, _mm256_slli_si256(v, 8));
  const __m256i low_total = _mm256_shuffle_epi32(v, _MM_SHUFFLE(3, 3, 3, 3));
  v = _mm256_add_epi32(v, _mm256_permute2x128_si256(low_total, low_total, 0x08));  // into the high half
  return _mm256_add_epi32(v, carry);
}
// The same for four int64 lanes.
__attribute__((target("avx2"))) inline __m256i prefixSum4Avx2(__m256i v, __m256i carry)
{
  v = _mm256_add_epi64(v, _mm256_slli_si256(v, 8));
  const __m256i low_total = _mm256_permute4x64_epi64(v, _MM_SHUFFLE(1, 1, 0, 0));
  v = _mm256_add_epi64(v, _mm256_blend_epi32(_mm256_setzero_si256(), low_total, 0xF0));
  return _mm256_add_epi64(v, carry);
}
__attribute__((target("avx2"))) inline __m256i lastLaneAvx2(__m256i v)
{
  return _mm256_permutevar8x32_epi32(v, _mm256_set1_epi32(7));
}

// Two vectors of four 64-bit masks (pixels 0-3 and 4-7) as eight 32-bit masks in pixel order.
__attribute__((target("avx2"))) inline __m256i lanesInPixelOrderAvx2(__m256i masks_0123, __m256i masks_4567)
{
  return _mm256_permute4x64_epi64(
      _mm256_castps_si256(
          _mm256_shuffle_ps(_mm256_castsi256_ps(masks_0123), _mm256_castsi256_ps(masks_4567), _MM_SHUFFLE(2, 0, 2, 0))),
      _MM_SHUFFLE(3, 1, 2, 0));
}
// The pixels of keys[0..7] without a point, as 32-bit masks in pixel order.
__attribute__((target("avx2"))) inline __m256i emptyPixelsAvx2(const std::uint64_t* keys)
{
  const __m256i empty_key = _mm256_set1_epi64x(-1);
  return lanesInPixelOrderAvx2(
      _mm256_cmpeq_epi64(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(keys)), empty_key),
      _mm256_cmpeq_epi64(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(keys + 4)), empty_key));
}

// depthPrefixSumsScalar for millimetres, eight pixels at a time, from the row's start; returns
// how many pixels it did, as rowKeysAvx2 does.
__attribute__((target("avx2"))) std::size_t depthPrefixSumsAvx2(const std::uint16_t* depth, const std::uint64_t* keys,
                                                                std::size_t width, std::int32_t* prefix_d,
                                                                std::int64_t* prefix_ud, std::int32_t* prefix_n)
{
  __m256i carry_d = _mm256_setzero_si256(), carry_ud = _mm256_setzero_si256(), carry_n = _mm256_setzero_si256();
  __m256i u8 = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  std::size_t u = 0;
  for (; u + 8 <= width; u += 8, u8 = _mm256_add_epi32(u8, _mm256_set1_epi32(8)))
  {
    const __m256i empty = emptyPixelsAvx2(keys + u);
    const __m256i d =
        _mm256_andnot_si256(empty, _mm256_cvtepu16_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(depth + u))));
    const __m256i ud = _mm256_mullo_epi32(d, u8);
    const __m256i sums_d = prefixSum8Avx2(d, carry_d);
    const __m256i sums_n = prefixSum8Avx2(_mm256_andnot_si256(empty, _mm256_set1_epi32(1)), carry_n);
    const __m256i sums_ud_0123 = prefixSum4Avx2(_mm256_cvtepi32_epi64(_mm256_castsi256_si128(ud)), carry_ud);
    carry_ud = _mm256_permute4x64_epi64(sums_ud_0123, _MM_SHUFFLE(3, 3, 3, 3));
    const __m256i sums_ud_4567 = prefixSum4Avx2(_mm256_cvtepi32_epi64(_mm256_extracti128_si256(ud, 1)), carry_ud);
    carry_ud = _mm256_permute4x64_epi64(sums_ud_4567, _MM_SHUFFLE(3, 3, 3, 3));
    carry_d = lastLaneAvx2(sums_d);
    carry_n = lastLaneAvx2(sums_n);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(prefix_d + u + 1), sums_d);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(prefix_n + u + 1), sums_n);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(prefix_ud + u + 1), sums_ud_0123);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(prefix_ud + u + 5), sums_ud_4567);
  }
  return u;
}

// One channel of eight packed BGR pixels as int32 lanes: the bytes the two masks pick from the
// pixels' first 16 bytes and their last 8.
__attribute__((target("avx2"))) inline __m256i channelAvx2(__m128i first, __m128i second, __m128i from_first,
                                                           __m128i from_second)
{
  return _mm256_cvtepu8_epi32(_mm_or_si128(_mm_shuffle_epi8(first, from_first), _mm_shuffle_epi8(second, from_second)));
}

// colourPrefixSumsScalar for packed BGR pixels (stride 3), eight pixels at a time from the row's
// start; returns how many pixels it did, as rowKeysAvx2 does.
__attribute__((target("avx2"))) std::size_t colourPrefixSumsAvx2(const unsigned char* colour, const std::uint64_t* keys,
                                                                 std::size_t width, detail::ColourPrefixSums& prefix)
{
  // Channel c of pixel i is byte 3 i + c of the 24: bytes 0-15 from the first load, 16-23 from the
  // second (-128: none).
  const __m128i blue_first =
      _mm_setr_epi8(0, 3, 6, 9, 12, 15, -128, -128, -128, -128, -128, -128, -128, -128, -128, -128);
  const __m128i blue_second =
      _mm_setr_epi8(-128, -128, -128, -128, -128, -128, 2, 5, -128, -128, -128, -128, -128, -128, -128, -128);
  const __m128i green_first =
      _mm_setr_epi8(1, 4, 7, 10, 13, -128, -128, -128, -128, -128, -128, -128, -128, -128, -128, -128);
  const __m128i green_second =
      _mm_setr_epi8(-128, -128, -128, -128, -128, 0, 3, 6, -128, -128, -128, -128, -128, -128, -128, -128);
  const __m128i red_first =
      _mm_setr_epi8(2, 5, 8, 11, 14, -128, -128, -128, -128, -128, -128, -128, -128, -128, -128, -128);
  const __m128i red_second =
      _mm_setr_epi8(-128, -128, -128, -128, -128, 1, 4, 7, -128, -128, -128, -128, -128, -128, -128, -128);
  __m256i carry_b = _mm256_setzero_si256(), carry_g = _mm256_setzero_si256(), carry_r = _mm256_setzero_si256();
  std::size_t u = 0;
  for (; u + 8 <= width; u += 8)
  {
    const __m128i first = _mm_loadu_si128(reinterpret_cast<const __m128i*>(colour + 3 * u));
    const __m128i second = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(colour + 3 * u + 16));
    const __m256i empty = emptyPixelsAvx2(keys + u);
    const __m256i sums_b =
        prefixSum8Avx2(_mm256_andnot_si256(empty, channelAvx2(first, second, blue_first, blue_second)), carry_b);
    const __m256i sums_g =
        prefixSum8Avx2(_mm256_andnot_si256(empty, channelAvx2(first, second, green_first, green_second)), carry_g);
    const __m256i sums_r =
        prefixSum8Avx2(_mm256_andnot_si256(empty, channelAvx2(first, second, red_first, red_second)), carry_r);
    carry_b = lastLaneAvx2(sums_b);
    carry_g = lastLaneAvx2(sums_g);
    carry_r = lastLaneAvx2(sums_r);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(prefix.blue.data() + u + 1), sums_b);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(prefix.green.data() + u + 1), sums_g);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(prefix.red.data() + u + 1), sums_r);
  }
  return u;
}

// For each set of eight pixels (bit i: pixel i), the positions of its pixels in order, one byte
// each: what packs a block's run starts together.
const std::array<std::uint64_t, 256> kSetBitPositions = []
{
  std::array<std::uint64_t, 256> table{};
  for (unsigned mask = 0; mask < 256; ++mask)
    for (unsigned bit = 0, n = 0; bit < 8; ++bit)
      if (mask & (1u << bit))
        table[mask] |= std::uint64_t(bit) << (8 * n++);
  return table;
}();

// rowRunsScalar eight pixels at a time from the row's start: the run starts found with vector
// compares, their run numbers with a prefix sum, and the starts packed together and stored at
// once (`starts` needs 7 slots past the last run). Returns how many pixels it did; `n_runs` gets
// the runs so far.
__attribute__((target("avx2"))) std::size_t rowRunsAvx2(const std::uint64_t* keys, std::size_t width,
                                                        std::int32_t& n_runs, std::int32_t* starts,
                                                        std::int32_t* run_of)
{
  __m256i last_run = _mm256_set1_epi32(n_runs - 1);
  __m256i u8 = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  std::size_t u = 0;
  for (; u + 8 <= width; u += 8, u8 = _mm256_add_epi32(u8, _mm256_set1_epi32(8)))
  {
    const __m256i same_0123 = _mm256_cmpeq_epi64(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(keys + u)),
                                                 _mm256_loadu_si256(reinterpret_cast<const __m256i*>(keys + u - 1)));
    const __m256i same_4567 = _mm256_cmpeq_epi64(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(keys + u + 4)),
                                                 _mm256_loadu_si256(reinterpret_cast<const __m256i*>(keys + u + 3)));
    // Pixels that start no run: no point, or the left neighbour's voxel.
    const __m256i no_start = _mm256_or_si256(lanesInPixelOrderAvx2(same_0123, same_4567), emptyPixelsAvx2(keys + u));
    const unsigned start_mask = unsigned(_mm256_movemask_ps(_mm256_castsi256_ps(no_start))) ^ 0xFFu;
    const __m256i packed = _mm256_permutevar8x32_epi32(
        u8, _mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(&kSetBitPositions[start_mask]))));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(starts + (_mm256_extract_epi32(last_run, 7) + 1)), packed);
    last_run = prefixSum8Avx2(_mm256_andnot_si256(no_start, _mm256_set1_epi32(1)), last_run);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(run_of + u), last_run);
    last_run = lastLaneAvx2(last_run);
  }
  n_runs = _mm256_extract_epi32(last_run, 7) + 1;
  return u;
}

bool cpuHasAvx2()
{
  // (__builtin_cpu_init: in case the first call runs in a static constructor, before libgcc's.)
  static const bool has_avx2 = []
  {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return has_avx2;
}
#endif

// The voxel keys of a row, eight pixels at a time when the CPU has AVX2.
template <class Depth>
void rowKeys(const Depth* depth, std::size_t width, const detail::DepthImageConstants& k, float v_minus_center_y,
             std::uint64_t* keys)
{
  std::size_t done = 0;
#ifdef RGBD_PT_AVX2_PATH
  if (cpuHasAvx2())
    done = rowKeysAvx2(depth, width, k, v_minus_center_y, keys);
#endif
  rowKeysScalar(depth, done, width, k, v_minus_center_y, keys);
}

// A row's prefix sums of depths, u times them and points, eight pixels at a time for millimetres
// when the CPU has AVX2.
template <class Depth, class DepthSum, class MomentSum>
void depthPrefixSums(const Depth* depth, const std::uint64_t* keys, std::size_t width, DepthSum* prefix_d,
                     MomentSum* prefix_ud, std::int32_t* prefix_n)
{
  prefix_d[0] = 0;
  prefix_ud[0] = 0;
  prefix_n[0] = 0;
  std::size_t done = 0;
#ifdef RGBD_PT_AVX2_PATH
  if constexpr (std::is_same<Depth, std::uint16_t>::value)
    if (cpuHasAvx2())
      done = depthPrefixSumsAvx2(depth, keys, width, prefix_d, prefix_ud, prefix_n);
#endif
  depthPrefixSumsScalar(depth, keys, done, width, prefix_d, prefix_ud, prefix_n);
}

// A row's prefix sums of blue, green and red, eight pixels at a time for packed pixels when the CPU
// has AVX2.
void colourPrefixSums(const unsigned char* colour, std::size_t stride, const std::uint64_t* keys, std::size_t width,
                      detail::ColourPrefixSums& prefix)
{
  prefix.blue[0] = prefix.green[0] = prefix.red[0] = 0;
  std::size_t done = 0;
#ifdef RGBD_PT_AVX2_PATH
  if (stride == 3 && cpuHasAvx2())
    done = colourPrefixSumsAvx2(colour, keys, width, prefix);
#endif
  colourPrefixSumsScalar(colour, stride, keys, done, width, prefix);
}

// A row's runs (rowRunsScalar), eight pixels at a time when the CPU has AVX2; returns their number.
std::int32_t rowRuns(const std::uint64_t* keys, std::size_t width, std::int32_t* starts, std::int32_t* run_of)
{
  std::int32_t n_runs = 0;
  std::size_t done = 0;
#ifdef RGBD_PT_AVX2_PATH
  if (cpuHasAvx2())
    done = rowRunsAvx2(keys, width, n_runs, starts, run_of);
#endif
  return rowRunsScalar(keys, done, width, n_runs, starts, run_of);
}

void checkParams(const VoxelFilterParams& p)
{
  if (!(p.voxel_size > 0.0f) || !std::isfinite(p.voxel_size))
    throw std::invalid_argument("voxel filter: voxel_size must be positive, got " + std::to_string(p.voxel_size));
  if (!(p.min_depth <= p.max_depth))
    throw std::invalid_argument("voxel filter: min_depth (" + std::to_string(p.min_depth) +
                                ") must not exceed max_depth (" + std::to_string(p.max_depth) + ")");
}
}  // namespace

VoxelFilter::VoxelFilter(const VoxelFilterParams& params)
{
  setParams(params);
}

void VoxelFilter::setParams(const VoxelFilterParams& params)
{
  checkParams(params);
  params_ = params;
}

void VoxelFilter::filter(const Cloud& input, Cloud& output) const
{
  filter(input, output, nullptr);
}

void VoxelFilter::filter(const Cloud& input, Cloud& output, cv::Mat* bgr) const
{
  const bool organized = input.height > 1 && std::size_t(input.width) * input.height == input.size();
  const std::size_t width = organized ? input.width : input.size();
  const std::size_t rows = organized ? input.height : 1;
  const bool fill_image = bgr != nullptr && organized;
  if (bgr)
  {
    if (fill_image)
      bgr->create(int(rows), int(width), CV_8UC3);
    else
      bgr->release();
  }
  accumulate(rows, width, organized,
             [&](std::size_t v)
             {
               const PointT* row = input.points.data() + v * width;
               if (fill_image)
               {
                 unsigned char* out = bgr->ptr<unsigned char>(int(v));
                 for (std::size_t u = 0; u < width; ++u, out += 3)
                 {
                   out[0] = row[u].b;
                   out[1] = row[u].g;
                   out[2] = row[u].r;
                 }
               }
               return CloudRow{row};
             });
  writeVoxels(output);
  output.header = input.header;
}

void VoxelFilter::filterDepthImage(const cv::Mat& depth, const CameraIntrinsics& intrinsics, const cv::Mat& bgr,
                                   Cloud& output) const
{
  const std::string problem = depthImageProblem(depth, intrinsics, bgr);
  if (!problem.empty())
    throw std::invalid_argument("voxel filter: " + problem);
  const std::size_t width = std::size_t(depth.cols);
  const unsigned char* black = nullptr;
  if (bgr.empty())
  {
    black_row_.assign(3 * width, 0);
    black = black_row_.data();
  }
  // An RGB image k times the depth image's size: pixel (u, v) takes the colour at (k u, k v).
  const std::size_t k = bgr.empty() ? 1 : std::size_t(bgr.cols) / width;
  const std::size_t bgr_stride = black ? 0 : 3 * k;
  const bool millimetres = depth.type() == CV_16UC1;
  detail::DepthImageConstants constants;
  constants.unit = millimetres ? double(0.001f) : 1.0;
  constants.constant_x = float(constants.unit / intrinsics.fx);
  constants.constant_y = float(constants.unit / intrinsics.fy);
  constants.center_x = float(intrinsics.cx);
  constants.center_y = float(intrinsics.cy);
  constants.inv_voxel = 1.0f / params_.voxel_size;
  constants.min_depth = params_.min_depth;
  constants.max_depth = params_.max_depth;
  auto colours = [&](std::size_t v) { return black ? black : bgr.ptr<unsigned char>(int(k * v)); };
  if (millimetres)
    accumulateDepthImage<std::uint16_t>(depth, constants, bgr_stride, colours);
  else
    accumulateDepthImage<float>(depth, constants, bgr_stride, colours);
  writeVoxels(output);
  output.header = pcl::PCLHeader();
}

std::string depthImageProblem(const cv::Mat& depth, const CameraIntrinsics& intrinsics, const cv::Mat& bgr)
{
  if (depth.empty())
    return "the depth image is empty";
  if (depth.type() != CV_16UC1 && depth.type() != CV_32FC1)
    return "the depth image must be 16UC1 (mm) or 32FC1 (m), got OpenCV type " + std::to_string(depth.type());
  if (!(std::isfinite(intrinsics.fx) && intrinsics.fx > 0.0 && std::isfinite(intrinsics.fy) && intrinsics.fy > 0.0 &&
        std::isfinite(intrinsics.cx) && std::isfinite(intrinsics.cy)))
    return "the intrinsics need finite positive fx, fy and finite cx, cy";
  if (depth.cols > kMaxDepthImageWidth)
    return "the depth image is " + std::to_string(depth.cols) + " pixels wide, more than the " +
           std::to_string(kMaxDepthImageWidth) + " the voxel filter takes";
  if (intrinsics.width != depth.cols || intrinsics.height != depth.rows)
    return "the depth image is " + std::to_string(depth.cols) + "x" + std::to_string(depth.rows) +
           ", its intrinsics are for " + std::to_string(intrinsics.width) + "x" + std::to_string(intrinsics.height);
  const bool whole_multiple =
      bgr.cols >= depth.cols && bgr.cols % depth.cols == 0 && bgr.rows == bgr.cols / depth.cols * depth.rows;
  if (!bgr.empty() && (bgr.type() != CV_8UC3 || !whole_multiple))
    return "the RGB image must be CV_8UC3 and the depth image's size or a whole multiple of it (registered), got " +
           std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows) + " of OpenCV type " + std::to_string(bgr.type()) +
           " for a " + std::to_string(depth.cols) + "x" + std::to_string(depth.rows) + " depth image";
  return std::string();
}

cv::Mat depthImageFromOrganizedCloud(const Cloud& organized, int type)
{
  if (type != CV_16UC1 && type != CV_32FC1)
    throw std::invalid_argument("depthImageFromOrganizedCloud: the type must be CV_16UC1 or CV_32FC1");
  cv::Mat depth(int(organized.height), int(organized.width), type);
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u)
    {
      const float z = organized.points[std::size_t(v) * organized.width + std::size_t(u)].z;
      const bool valid = std::isfinite(z) && z > 0.0f;
      if (type == CV_32FC1)
        depth.at<float>(v, u) = valid ? z : std::numeric_limits<float>::quiet_NaN();
      else
        depth.at<std::uint16_t>(v, u) = valid ? std::uint16_t(std::min(65535.0f, std::round(z * 1000.0f))) : 0;
    }
  return depth;
}

template <class RowAt>
void VoxelFilter::accumulate(std::size_t rows, std::size_t width, bool organized, RowAt&& row_at) const
{
  const float inv = 1.0f / params_.voxel_size;
  const float min_depth = params_.min_depth, max_depth = params_.max_depth;
  std::vector<VoxelSum>& voxels = sums_;
  voxels.clear();
  VoxelTable table(slot_keys_, slot_voxels_, voxels);

  // Organized input: a point usually falls in the voxel of its left neighbour (a box test on
  // p / voxel_size, the very product the voxel index is the floor of, so no conversion), or
  // else in that of the pixel above it, so most points need neither a floor nor a hash look-up.
  std::vector<std::uint64_t>& above_key = above_key_;
  std::vector<std::int32_t>& above_voxel = above_voxel_;
  above_key.assign(organized ? width : 0, kEmptyKey);
  above_voxel.assign(organized ? width : 0, -1);

  for (std::size_t v = 0; v < rows; ++v)
  {
    const auto row = row_at(v);
    // The current voxel's box in voxel units, and its sums kept in registers until it changes.
    float lo_x = 1.0f, lo_y = 1.0f, lo_z = 1.0f, hi_x = 0.0f, hi_y = 0.0f, hi_z = 0.0f;  // empty
    std::uint64_t key = kEmptyKey;
    std::int32_t current = -1;
    float sx = 0.0f, sy = 0.0f, sz = 0.0f;
    std::uint32_t sr = 0, sg = 0, sb = 0, sn = 0;
    for (std::size_t u = 0; u < width; ++u)
    {
      const float z = row.z(u);
      // NaN fails both comparisons, so this also drops points without depth.
      if (!(z >= min_depth && z <= max_depth))
        continue;
      const float x = row.x(u), y = row.y(u);
      const float fx = x * inv, fy = y * inv, fz = z * inv;
      const bool same_voxel = fx >= lo_x && fx < hi_x && fy >= lo_y && fy < hi_y && fz >= lo_z && fz < hi_z;
      if (!same_voxel)
      {
        if (current >= 0)
        {
          addTo(voxels[current], sx, sy, sz, sr, sg, sb, sn);
          sx = sy = sz = 0.0f;
          sr = sg = sb = sn = 0;
        }
        current = -1;
        // Also false for NaN and inf.
        if (!(std::fabs(fx) < kMaxVoxelCoordinate && std::fabs(fy) < kMaxVoxelCoordinate &&
              std::fabs(fz) < kMaxVoxelCoordinate))
        {
          lo_x = 1.0f;
          hi_x = 0.0f;
          continue;
        }
        const int ix = floorToInt(fx), iy = floorToInt(fy), iz = floorToInt(fz);
        key = packKey(ix, iy, iz);
        current = organized && above_key[u] == key ? above_voxel[u] : table.find(key);
        lo_x = float(ix);
        lo_y = float(iy);
        lo_z = float(iz);
        hi_x = lo_x + 1.0f;
        hi_y = lo_y + 1.0f;
        hi_z = lo_z + 1.0f;
      }
      if (organized)
      {
        above_key[u] = key;
        above_voxel[u] = current;
      }
      sx += x;
      sy += y;
      sz += z;
      row.addColour(u, sr, sg, sb);
      ++sn;
    }
    if (current >= 0)
      addTo(voxels[current], sx, sy, sz, sr, sg, sb, sn);
  }
}

template <class Depth, class ColourRowAt>
void VoxelFilter::accumulateDepthImage(const cv::Mat& depth, const detail::DepthImageConstants& k,
                                       std::size_t bgr_stride, ColourRowAt&& colour_row_at) const
{
  // A run's points are summed as the sums of its depths and of u times them, a few adds per
  // pixel; its x, y and z follow from them once per run (x = constant_x (sum(u d) - center_x
  // sum(d)), ...), equal to the sums of the points' floats within float rounding.
  const std::size_t width = std::size_t(depth.cols), rows = std::size_t(depth.rows);
  std::vector<VoxelSum>& voxels = sums_;
  voxels.clear();
  VoxelTable table(slot_keys_, slot_voxels_, voxels);
  row_keys_.resize(width + 1);
  row_keys_[0] = kEmptyKey;  // keys[-1]: the left neighbour of a row's first pixel has no point
  std::uint64_t* const keys = row_keys_.data() + 1;
  std::vector<detail::DepthRun>& runs = runs_;
  std::vector<detail::DepthRun>& above_runs = above_runs_;
  runs.resize(width);  // at most one run per pixel
  above_runs.resize(width);
  run_starts_.resize(width + 8);  // one per run, the row's end, and rowRunsAvx2's spare slots
  std::int32_t* const starts = run_starts_.data();
  // The run of each pixel (of an earlier one for pixels without a point; -1 before the first),
  // in this row and the row above.
  std::vector<std::int32_t>& run_of = run_of_;
  std::vector<std::int32_t>& above_run_of = above_run_of_;
  run_of.resize(width);
  above_run_of.assign(width, -1);
  // The row's sums before each pixel.
  auto& depth_sums = std::get<std::is_same<Depth, float>::value>(std::tie(millimetre_sums_, metre_sums_));
  depth_sums.depth.resize(width + 1);
  depth_sums.moment.resize(width + 1);
  prefix_colour_.blue.resize(width + 1);
  prefix_colour_.green.resize(width + 1);
  prefix_colour_.red.resize(width + 1);
  prefix_n_.resize(width + 1);
  auto* const prefix_d = depth_sums.depth.data();
  auto* const prefix_ud = depth_sums.moment.data();
  const std::int32_t* const prefix_b = prefix_colour_.blue.data();
  const std::int32_t* const prefix_g = prefix_colour_.green.data();
  const std::int32_t* const prefix_r = prefix_colour_.red.data();
  std::int32_t* const prefix_n = prefix_n_.data();

  for (std::size_t v = 0; v < rows; ++v)
  {
    const Depth* row = depth.ptr<Depth>(int(v));
    const float v_minus_center_y = float(int(v)) - k.center_y;
    rowKeys(row, width, k, v_minus_center_y, keys);

    // The row's runs (pixels of one voxel, rowRuns), and its sums up to each pixel in prefix
    // arrays, each in a vectorized pass of its own: a run's sums are the differences of the prefix
    // sums at its end and its start.
    const std::int32_t n_runs = rowRuns(keys, width, starts, run_of.data());
    starts[n_runs] = std::int32_t(width);  // where the last run ends
    depthPrefixSums(row, keys, width, prefix_d, prefix_ud, prefix_n);
    colourPrefixSums(colour_row_at(v), bgr_stride, keys, width, prefix_colour_);
    detail::DepthRun* const slots = runs.data();

    // Their voxels: a run usually lies in the voxel of the run above its first or last pixel, or
    // of the run before the previous one (depth noise flips points between two voxels), or of the
    // previous one (pixels without a point between them), which needs no hash look-up.
    auto voxelAbove = [&](std::int32_t u, std::uint64_t key)
    {
      const std::int32_t a = above_run_of[std::size_t(u)];
      return a >= 0 && above_runs[std::size_t(a)].key == key ? above_runs[std::size_t(a)].voxel : -1;
    };
    for (std::int32_t r = 0; r < n_runs; ++r)
    {
      detail::DepthRun& s = slots[r];
      const std::int32_t start = starts[r], end = starts[r + 1];
      s.key = keys[start];
      std::int32_t voxel = voxelAbove(start, s.key);
      if (voxel < 0)
        voxel = voxelAbove(end - 1, s.key);
      if (voxel < 0 && r >= 2 && slots[r - 2].key == s.key)
        voxel = slots[r - 2].voxel;
      if (voxel < 0 && r >= 1 && slots[r - 1].key == s.key)
        voxel = slots[r - 1].voxel;
      if (voxel < 0)
        voxel = table.find(s.key);
      s.voxel = voxel;
    }
    // The runs' sums: the row's prefix sums at a run's end minus those at its start (a loop of its
    // own, without the branches of the one above).
    for (std::int32_t r = 0; r < n_runs; ++r)
    {
      const std::size_t first = std::size_t(starts[r]), last = std::size_t(starts[r + 1]);
      const double sum_d = double(prefix_d[last] - prefix_d[first]);
      const double sum_ud = double(prefix_ud[last] - prefix_ud[first]);
      const double x = double(k.constant_x) * (sum_ud - double(k.center_x) * sum_d);
      const double y = double(k.constant_y) * double(v_minus_center_y) * sum_d;
      addTo(voxels[std::size_t(slots[r].voxel)], float(x), float(y), float(k.unit * sum_d),
            std::uint32_t(prefix_r[last] - prefix_r[first]), std::uint32_t(prefix_g[last] - prefix_g[first]),
            std::uint32_t(prefix_b[last] - prefix_b[first]), std::uint32_t(prefix_n[last] - prefix_n[first]));
    }
    std::swap(runs, above_runs);
    std::swap(run_of, above_run_of);
  }
}

void VoxelFilter::writeVoxels(Cloud& output) const
{
  const std::vector<VoxelSum>& voxels = sums_;
  output.points.resize(voxels.size());
  for (std::size_t i = 0; i < voxels.size(); ++i)
  {
    const VoxelSum& v = voxels[i];
    PointT& q = output.points[i];
    const float inv_n = 1.0f / static_cast<float>(v.n);
    q.x = v.x * inv_n;
    q.y = v.y * inv_n;
    q.z = v.z * inv_n;
    const std::uint32_t half = v.n / 2;
    q.r = static_cast<std::uint8_t>((v.r + half) / v.n);
    q.g = static_cast<std::uint8_t>((v.g + half) / v.n);
    q.b = static_cast<std::uint8_t>((v.b + half) / v.n);
    q.a = 255;
  }
  output.width = static_cast<std::uint32_t>(output.points.size());
  output.height = 1;
  output.is_dense = true;
}
}  // namespace rgbd_people_tracking
