// libm_probe: prints glibc's sin, cos, exp, log, pow and atan2 (double and float) of a fixed set
// of arguments as raw bits, so a test can see whether GLIBC_TUNABLES changed the variants in use.
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>

int main() {
  std::uint64_t mix = 0;
  int n = 0;
  for (int i = 1; i <= 200000; ++i) {
    const double x = i * 0.000123456789 + 1e-3, y = 1.0 / x;
    const double d[] = {std::sin(x * 7.1), std::cos(x * 3.3), std::exp(x), std::log(x), std::pow(x, 2.4), std::atan2(x, y)};
    const float f = static_cast<float>(x);
    const float g[] = {std::sin(f * 7.1f), std::cos(f), std::exp(f), std::log(f), std::pow(f, 2.4f), std::atan2(f, 0.7f)};
    for (double v : d) mix = mix * 1099511628211ull ^ std::bit_cast<std::uint64_t>(v), ++n;
    for (float v : g) mix = mix * 1099511628211ull ^ std::bit_cast<std::uint32_t>(v), ++n;
  }
  std::printf("%d %016llx\n", n, static_cast<unsigned long long>(mix));
  return 0;
}
