// An LD_PRELOAD helper for bench/heap_profile.sh: every 2 s, when the process's resident size has
// grown by 200 MB since the last sample, writes tcmalloc's heap sample (what is live, by the
// stack that allocated it) to $ZOMEFAB_HEAP_PREFIX.N.RSS_MB.heap, for google-pprof. The sample
// needs the full tcmalloc preloaded before it (libtcmalloc.so.4: the programs' tcmalloc_minimal
// does not sample) and TCMALLOC_SAMPLE_PARAMETER set; the script does both.
#include <gperftools/malloc_extension.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>

namespace {
long resident_mb() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::atol(line.c_str() + 6) / 1024;
  return 0;
}

__attribute__((constructor)) void start_sampling() {
  const char* prefix = std::getenv("ZOMEFAB_HEAP_PREFIX");
  if (!prefix) return;
  std::thread([p = std::string(prefix)] {
    long last = 0;
    for (int n = 0;; sleep(2)) {
      const long rss = resident_mb();
      if (rss < last + 200) continue;
      std::string sample;
      MallocExtension::instance()->GetHeapSample(&sample);
      std::ofstream(p + "." + std::to_string(n++) + "." + std::to_string(rss) + "MB.heap") << sample;
      last = rss;
    }
  }).detach();
}
}  // namespace
