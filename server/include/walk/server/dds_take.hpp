#pragma once
// Takes every sample of a DDS reader on loan, 64 at a time, and calls f for each valid one:
// f(sample) or f(sample, info). Used by the server's request readers and the client's status,
// state and alarm readers.
#include <dds/dds.h>

#include <type_traits>

namespace walk::server {

template <typename T, typename F>
void takeAll(dds_entity_t reader, F&& f) {
  constexpr int kMax = 64;
  void* samples[kMax];
  dds_sample_info_t infos[kMax];
  for (;;) {
    samples[0] = nullptr;
    const dds_return_t n = dds_take(reader, samples, infos, kMax, kMax);
    if (n <= 0) return;
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const T& sample = *static_cast<const T*>(samples[i]);
      if constexpr (std::is_invocable_v<F&, const T&, const dds_sample_info_t&>)
        f(sample, infos[i]);
      else
        f(sample);
    }
    dds_return_loan(reader, samples, n);
    if (n < kMax) return;
  }
}

}  // namespace walk::server
