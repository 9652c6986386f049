// The ASan build's own check (ctest sanitizer_check, built only under -fsanitize=address): the
// Eigen allocator this build uses, and a deliberate heap-buffer-overflow that ASan must report.
// Its ctest passes only on ASan's report (PASS_REGULAR_EXPRESSION; the exit status is ignored).
//
// tools/test.sh --sanitize compiles with EIGEN_MALLOC_ALREADY_ALIGNED=1 so that Eigen's
// aligned_malloc/aligned_free are plain malloc/free, as in Debian's unsanitized DART (otherwise a
// matrix DART allocates and primer's code frees is a false report). That is valid only if malloc
// is 16-byte aligned under ASan and Eigen wants no more (EIGEN_DEFAULT_ALIGN_BYTES 16): printed
// here, and the ctest's expression requires "malloc_already_aligned=1 align=16 misaligned=0"
// when DART is linked.
#include <Eigen/Core>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

int main(int argc, char**) {
  long misaligned = 0;
  std::vector<void*> blocks;
  for (std::size_t size = 16; size < 70000; size += (size < 512 ? 8 : 977)) {
    void* p = std::malloc(size);
    if (reinterpret_cast<std::uintptr_t>(p) % 16 != 0) ++misaligned;
    blocks.push_back(p);
    Eigen::VectorXd v(static_cast<Eigen::Index>(size / 8));
    if (reinterpret_cast<std::uintptr_t>(v.data()) % 16 != 0) ++misaligned;
  }
  for (void* p : blocks) std::free(p);
  std::fprintf(stderr, "sanitizer_check: malloc_already_aligned=%d align=%d misaligned=%ld\n",
              int(EIGEN_MALLOC_ALREADY_ALIGNED), int(EIGEN_DEFAULT_ALIGN_BYTES), misaligned);

  // One element past the end of an Eigen vector's heap storage (the index is opaque to the
  // compiler, so the write is neither diagnosed at compile time nor optimised away).
  Eigen::VectorXd v = Eigen::VectorXd::Zero(3);
  volatile Eigen::Index i = v.size() + (argc - 1);
  v.data()[i] = 1.0;
  std::fprintf(stderr, "sanitizer_check: the overflow was not reported (sum %g)\n", v.sum());
  return 0;
}
