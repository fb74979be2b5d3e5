// The inputs the fuzz targets (tests/fuzz) found faults with, kept in
// tests/fuzz/regressions/, each through the parser it broke: now a clean
// error naming the file and what is wrong, or (for a dependency's own
// fault, left to it) at least no crash.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>

#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>

#include "replay/log/log_input.h"
#include "tests/support/temp_dir.h"
#include "tests/support/test_support.h"
#include "twin/errors.h"
#include "twin/mesh.h"
#include "twin/urdf_loader.h"

namespace egotwin {
namespace {

std::string regression(const std::string& name) { return std::string(EGOTWIN_FUZZ_REGRESSIONS) + "/" + name; }

std::string bytesOf(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}


// fuzz_urdf: a <joint> our index read but urdfdom did not (a name with '&'
// in it) was looked up and dereferenced as null.
TEST(FuzzRegressions, UrdfJointUrdfdomDidNotTakeIsAnError) {
  const std::string path = regression("urdf_joint_outside_the_robot.urdf");
  twin::UrdfOptions options;
  options.allow_missing_meshes = true;
  const std::string why = test::errorOf([&] { twin::loadUrdf(path, options); });
  EXPECT_NE(why.find("not a joint of the robot"), std::string::npos) << why;
  EXPECT_NE(why.find(path), std::string::npos) << why;
}

// fuzz_egodex: a dataset whose shape claimed 2^57 values was allocated
// before it was read (out of memory).
TEST(FuzzRegressions, EgoDexShapeLargerThanTheFileIsRefused) {
  const std::string path = regression("egodex_shape_larger_than_the_file.hdf5");
  const std::string why = test::errorOf([&] { replay::openLog(path, "egodex", {}); });
  EXPECT_NE(why.find("more than the file can hold"), std::string::npos) << why;
}

// fuzz_egodex: a corrupt superblock leaks inside HDF5 1.10.8 when it
// fails to open (its own fault, suppressed in tests/fuzz/lsan.supp); the
// importer says what is wrong.
TEST(FuzzRegressions, EgoDexCorruptSuperblockIsAnError) {
  const std::string path = regression("egodex_corrupt_superblock.hdf5");
  const std::string why = test::errorOf([&] { replay::openLog(path, "egodex", {}); });
  EXPECT_NE(why.find("cannot be opened as an HDF5 file"), std::string::npos) << why;
}

// fuzz_egodex: HDF5 1.10.8 hangs reading a variable-length string
// attribute of this file (inside H5Aread); EgoDex is read in a child process
// stopped at its time limit, so the import ends with an error naming the
// file instead of never ending.
TEST(FuzzRegressions, EgoDexFileThatHangsHdf5EndsInAnError) {
  const std::string path = regression("egodex_hdf5_hangs_reading_an_attribute.hdf5");
  replay::ImportOptions options;
  options.reader_timeout_s = 1;
  const auto start = std::chrono::steady_clock::now();
  const std::string why = test::errorOf([&] { replay::openLog(path, "egodex", options); });
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_NE(why.find("did not finish in 1 s"), std::string::npos) << why;
  EXPECT_NE(why.find(path), std::string::npos) << why;
  EXPECT_LT(seconds, 30) << "stopped at its limit, give or take the kill";
}

// fuzz_egodex: HDF5 1.10.8 reads past a global heap collection of this
// file (memcpy of overlapping ranges in H5HG_read, from H5Aread) and, without
// the sanitizers, dies of SIGSEGV. The child process that reads EgoDex dies
// instead of the importer's: an error naming the file.
TEST(FuzzRegressions, EgoDexFileThatCrashesHdf5EndsInAnError) {
  const std::string path = regression("egodex_hdf5_global_heap_overlap.hdf5");
  const std::string why = test::errorOf([&] { replay::openLog(path, "egodex", {}); });
  EXPECT_NE(why.find("ended without an answer"), std::string::npos) << why;
  EXPECT_NE(why.find(path), std::string::npos) << why;
}

// fuzz_egodex: HDF5 1.10.8 allocates what this file's chunk sizes claim,
// gigabytes, inside H5Dread; the reader's child process has a bounded
// address space, so the allocation fails and the import is an error.
TEST(FuzzRegressions, EgoDexFileThatMakesHdf5AllocateGigabytesEndsInAnError) {
  const std::string path = regression("egodex_hdf5_allocates_past_the_file.hdf5");
  const std::string why = test::errorOf([&] { replay::openLog(path, "egodex", {}); });
  EXPECT_NE(why.find("cannot be read"), std::string::npos) << why;
  EXPECT_NE(why.find(path), std::string::npos) << why;
  // The reader's child, measured from a process of the test's own (whose
  // only child it is): within its 1 GiB of address space beyond the parent's.
  const pid_t pid = ::fork();
  if (pid == 0) {
    try {
      replay::openLog(path, "egodex", {});
    } catch (const std::exception&) {
    }
    rusage children{};
    ::getrusage(RUSAGE_CHILDREN, &children);
    ::_exit(children.ru_maxrss < (3 << 19) ? 0 : 1);  // KB: 1.5 GB
  }
  int status = -1;
  ::waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "the reader's child grew past 1.5 GB";
}

// fuzz_log: a .npz member whose header claimed 4 GB from a few deflated
// bytes was allocated before inflating.
TEST(FuzzRegressions, NpzMemberSizeBeyondDeflateIsRefused) {
  test::TempDir dir;
  const std::string bytes = bytesOf(regression("npz_member_size_beyond_deflate.bin"));
  const std::string path = dir.write("left.npz", bytes.substr(1));  // the target's first byte picks .npz
  const std::string why = test::errorOf([&] { replay::openLog(path, "npy", {}); });
  EXPECT_NE(why.find("more than deflate can give"), std::string::npos) << why;
}

// fuzz_mesh: a malformed ASCII STL leaks inside assimp 5.2.5 (its own fault,
// suppressed in tests/fuzz/lsan.supp); here it must still be a clean error.
TEST(FuzzRegressions, MalformedAsciiStlIsAnError) {
  test::TempDir dir;
  const std::string bytes = bytesOf(regression("mesh_stl_leak_in_assimp.bin"));
  const std::string path = dir.write("mesh.stl", bytes.substr(1));  // the target's first byte picks STL
  EXPECT_FALSE(test::errorOf([&] { twin::loadMesh(path, Eigen::Vector3d::Ones()); }).empty());
}

}  // namespace
}  // namespace egotwin
