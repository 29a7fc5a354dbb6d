// One core's memory bandwidth against the number of arrays a loop streams at once: the figure
// behind BENCHMARKS.md's account of why the step's per-element cost rises past the caches on
// one thread. Each case reads R arrays and writes W arrays of doubles, element by element in one
// loop, either as R + W separate arrays (structure of arrays) or as one array of records of R
// (and one of W) doubles. Bytes count every read, every write and the write's line fill. Best of
// seven passes over arrays far larger than the caches. Not a test, not run by CI.
//   build/bin/stream_bench [elements per array, default 4194304]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace {

template <int R, int W, bool Records>
void run_case(std::size_t n) {
  std::vector<std::vector<double>> in(Records ? 1 : R, std::vector<double>(Records ? n * R : n, 1.0));
  std::vector<std::vector<double>> out(Records ? 1 : W, std::vector<double>(Records ? n * W : n, 0.0));
  const double* rp[R];
  double* wp[W];
  for (int k = 0; k < R; ++k) rp[k] = Records ? in[0].data() + k : in[k].data();
  for (int k = 0; k < W; ++k) wp[k] = Records ? out[0].data() + k : out[k].data();
  constexpr std::size_t rs = Records ? R : 1, ws = Records ? W : 1;  // strides
  double best = 1e30;
  for (int pass = 0; pass < 7; ++pass) {
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t e = 0; e < n; ++e) {
      double sum = 0;
      for (int k = 0; k < R; ++k) sum += rp[k][rs * e];
      for (int k = 0; k < W; ++k) wp[k][ws * e] = sum;
    }
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  const double bytes = static_cast<double>(n) * sizeof(double) * (R + 2 * W);
  std::printf("%-7s %2d read, %2d written: %6.2f GB/s, %6.2f ns per element\n", Records ? "records" : "arrays", R, W,
              bytes / best / 1e9, best / static_cast<double>(n) * 1e9);
}

}  // namespace

int main(int argc, char** argv) {
  const std::size_t n = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : std::size_t{1} << 22;
  if (n == 0) {
    std::fprintf(stderr, "stream_bench: the argument is the number of elements per array, a positive integer\n");
    return 2;
  }
  run_case<2, 1, false>(n);
  run_case<8, 4, false>(n);
  run_case<8, 4, true>(n);
  run_case<16, 8, false>(n);
  run_case<16, 8, true>(n);
  run_case<24, 4, false>(n);
  run_case<24, 4, true>(n);
  return 0;
}
