// The row scan's vector versions against the scalar rule, on random rows of every width near the
// vector sizes (the last block overlaps the one before it) and every radius the options allow
// to be small; the 3-row average's versions against its formula.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "stripe_scan.hpp"

namespace {

using stereo::stripe_scan::ScanRowFunction;

struct Scanned {
  std::vector<std::uint8_t> d;
  std::vector<std::int32_t> xs;
};

Scanned Scan(ScanRowFunction scan, const std::vector<std::uint8_t>& stripes,
             const std::vector<std::uint8_t>* ambient, int radius, std::uint8_t threshold) {
  const int width = static_cast<int>(stripes.size());
  Scanned out{std::vector<std::uint8_t>(width), std::vector<std::int32_t>(width + 1)};
  const int n = scan(stripes.data(), ambient ? ambient->data() : nullptr, width, radius, threshold,
                     out.d.data(), out.xs.data());
  out.xs.resize(n);
  return out;
}

// The rule written out pixel by pixel.
Scanned Reference(const std::vector<std::uint8_t>& stripes,
                  const std::vector<std::uint8_t>* ambient, int radius, std::uint8_t threshold) {
  const int width = static_cast<int>(stripes.size());
  Scanned out{std::vector<std::uint8_t>(width), {}};
  for (int x = 0; x < width; ++x) {
    out.d[x] = static_cast<std::uint8_t>(std::max(stripes[x] - (ambient ? (*ambient)[x] : 0), 0));
  }
  const int margin = std::max(1, radius);
  for (int x = margin; x < width - margin; ++x) {
    const int c = out.d[x], base = std::min(out.d[x - radius], out.d[x + radius]);
    if (c >= threshold && c - base >= threshold && c > out.d[x - 1] && c >= out.d[x + 1]) {
      out.xs.push_back(x);
    }
  }
  return out;
}

std::vector<ScanRowFunction> Versions() {
  std::vector<ScanRowFunction> versions{&stereo::stripe_scan::ScanRowPortable};
#if defined(HMI_STRIPE_SCAN_AVX2)
  if (__builtin_cpu_supports("avx2")) versions.push_back(&stereo::stripe_scan::ScanRowAvx2);
#endif
  return versions;
}

TEST(StripeScan, EveryVersionFindsTheScalarRulesCandidates) {
  std::mt19937 rng(760);
  std::uniform_int_distribution<int> byte(0, 255), small(0, 40);
  int rows = 0, candidates = 0;
  for (int width : {3, 7, 15, 16, 17, 31, 32, 33, 38, 47, 63, 64, 65, 100, 640, 641}) {
    for (int radius = 1; radius <= 4; ++radius) {
      for (int trial = 0; trial < 6; ++trial) {
        // Stripe-like rows (sparse peaks over a dim background, plateaus, saturation) and
        // uniformly random ones.
        std::vector<std::uint8_t> stripes(width), ambient(width);
        for (int x = 0; x < width; ++x) {
          ambient[x] = static_cast<std::uint8_t>(small(rng));
          const bool peak = trial % 2 == 0 && x % 9 < 2;
          stripes[x] = static_cast<std::uint8_t>(
              peak ? std::min(255, ambient[x] + 60 + small(rng) * 5) : byte(rng) / (trial + 1));
        }
        const auto threshold = static_cast<std::uint8_t>(1 + small(rng));
        for (const auto* amb : {&ambient, static_cast<std::vector<std::uint8_t>*>(nullptr)}) {
          const Scanned want = Reference(stripes, amb, radius, threshold);
          for (const ScanRowFunction scan : Versions()) {
            const Scanned got = Scan(scan, stripes, amb, radius, threshold);
            ASSERT_EQ(got.d, want.d) << "width " << width << " radius " << radius;
            ASSERT_EQ(got.xs, want.xs) << "width " << width << " radius " << radius;
          }
          ++rows;
          candidates += static_cast<int>(want.xs.size());
        }
      }
    }
  }
  EXPECT_GT(candidates, rows);  // the rows did hold candidates
}

TEST(StripeScan, EveryAverageRowVersionIsTheRoundedMeanOfThree) {
  // Every width near the vector sizes (the last block overlaps), random rows and the extremes
  // (all 0, all 255, sums whose thirds round either way).
  std::vector<stereo::stripe_scan::AverageRowFunction> versions{
      &stereo::stripe_scan::AverageRowPortable};
#if defined(HMI_STRIPE_SCAN_AVX2)
  if (__builtin_cpu_supports("avx2")) versions.push_back(&stereo::stripe_scan::AverageRowAvx2);
#endif
  std::mt19937 rng(761);
  std::uniform_int_distribution<int> byte(0, 255);
  for (int width : {1, 15, 16, 17, 31, 32, 33, 47, 63, 64, 65, 640, 641}) {
    for (int trial = 0; trial < 8; ++trial) {
      std::vector<std::uint8_t> a(width), b(width), c(width), want(width);
      for (int x = 0; x < width; ++x) {
        a[x] = static_cast<std::uint8_t>(trial == 0 ? 255 : trial == 1 ? 0 : byte(rng));
        b[x] = static_cast<std::uint8_t>(trial == 0 ? 255 : trial == 1 ? x % 3 : byte(rng));
        c[x] = static_cast<std::uint8_t>(trial == 0 ? 254 : byte(rng));
        want[x] = static_cast<std::uint8_t>((a[x] + b[x] + c[x] + 1) / 3);
      }
      for (const auto average : versions) {
        std::vector<std::uint8_t> got(width);
        average(a.data(), b.data(), c.data(), width, got.data());
        ASSERT_EQ(got, want) << "width " << width << " trial " << trial;
      }
    }
  }
  EXPECT_NE(stereo::stripe_scan::SelectAverageRow(), nullptr);
}

TEST(StripeScan, SelectsAVersionThisCpuRuns) {
  const ScanRowFunction scan = stereo::stripe_scan::SelectScanRow();
  ASSERT_NE(scan, nullptr);
#if defined(HMI_STRIPE_SCAN_AVX2)
  if (__builtin_cpu_supports("avx2")) {
    EXPECT_EQ(scan, &stereo::stripe_scan::ScanRowAvx2);
  }
#endif
}

}  // namespace
