// Checkpoints: a round trip restores parameters and optimizer state bit for bit; every kind
// of bad file (wrong magic, other version, truncated anywhere, a flipped byte, another
// architecture, other tensor shapes, missing optimizer state, trailing bytes) is a
// CheckpointError with a message naming the problem, and nothing is written into the nets.

#include "src/nn/checkpoint.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>

#include "src/nn/confidence_net.h"
#include "src/nn/depth_net.h"

namespace zdepth::nn {
namespace {

namespace fs = std::filesystem;

class CheckpointTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("zdepth_ckpt_" + std::to_string(getpid()));
    fs::create_directories(dir_);
    path_ = (dir_ / "model.ckpt").string();
    depth_.parameters().InitGlorot(1);
    conf_.parameters().InitGlorot(2);
    for (std::size_t i = 0; i < depth_.parameter_count(); ++i) depth_.parameters().gradients()[i] = 0.01f * (i % 7);
    adam_.Step(&depth_.parameters());
    adam_.Step(&depth_.parameters());
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::vector<CheckpointSection> Sections(DepthNet<float>* d, ConfidenceNet<float>* c, Adam<float>* a) {
    return {{"depthnet", d->config().Describe(), &d->parameters(), a},
            {"confidencenet", c->config().Describe(), &c->parameters(), nullptr}};
  }
  std::string Read() {
    std::ifstream in(path_, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
  void Write(const std::string& bytes) { std::ofstream(path_, std::ios::binary) << bytes; }
  // Loading into fresh nets must throw a CheckpointError mentioning `needle`, leaving them untouched.
  void ExpectRejected(const std::string& needle) {
    DepthNet<float> d(DepthNetConfig::Tiny());
    ConfidenceNet<float> c(ConfidenceNetConfig::Tiny());
    Adam<float> a(d.parameter_count(), [](std::int64_t) { return 1e-4; });
    try {
      LoadCheckpoint(path_, Sections(&d, &c, &a));
      FAIL() << "accepted a bad checkpoint (expected: " << needle << ")";
    } catch (const CheckpointError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path_), std::string::npos) << e.what();
    }
    for (std::size_t i = 0; i < d.parameter_count(); ++i) ASSERT_EQ(d.parameters().values()[i], 0.0f);
    EXPECT_EQ(a.step(), 0);
  }

  fs::path dir_;
  std::string path_;
  DepthNet<float> depth_{DepthNetConfig::Tiny()};
  ConfidenceNet<float> conf_{ConfidenceNetConfig::Tiny()};
  Adam<float> adam_{depth_.parameter_count(), [](std::int64_t) { return 1e-3; }};
};

TEST_F(CheckpointTest, RoundTripRestoresParametersAndOptimizerState) {
  SaveCheckpoint(path_, Sections(&depth_, &conf_, &adam_));
  EXPECT_FALSE(fs::exists(path_ + ".tmp." + std::to_string(getpid())));
  DepthNet<float> d(DepthNetConfig::Tiny());
  ConfidenceNet<float> c(ConfidenceNetConfig::Tiny());
  Adam<float> a(d.parameter_count(), [](std::int64_t) { return 1e-3; });
  LoadCheckpoint(path_, Sections(&d, &c, &a));
  EXPECT_EQ(0, std::memcmp(d.parameters().values(), depth_.parameters().values(), d.parameter_count() * 4));
  EXPECT_EQ(0, std::memcmp(c.parameters().values(), conf_.parameters().values(), c.parameter_count() * 4));
  EXPECT_EQ(0, std::memcmp(a.first_moment(), adam_.first_moment(), a.size() * 4));
  EXPECT_EQ(0, std::memcmp(a.second_moment(), adam_.second_moment(), a.size() * 4));
  EXPECT_EQ(a.step(), 2);
  // Saving again replaces the file in place (rename over the old one).
  SaveCheckpoint(path_, Sections(&depth_, &conf_, &adam_));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator{}), 1);
}

TEST_F(CheckpointTest, StoresTheCallersMetadataUnderTheHash) {
  const std::string text = "format=x\nstep=12\n";
  SaveCheckpoint(path_, Sections(&depth_, &conf_, &adam_), text);
  EXPECT_EQ(ReadCheckpointMetadata(path_), text);
  DepthNet<float> d(DepthNetConfig::Tiny());
  ConfidenceNet<float> c(ConfidenceNetConfig::Tiny());
  std::string read;
  LoadCheckpoint(path_, Sections(&d, &c, nullptr), &read);
  EXPECT_EQ(read, text);
  std::string bytes = Read();
  const std::size_t at = bytes.find("step=12");
  ASSERT_NE(at, std::string::npos);
  bytes[at + 5] = '3';  // a changed metadata byte fails the hash
  Write(bytes);
  EXPECT_THROW(ReadCheckpointMetadata(path_), CheckpointError);
}

TEST_F(CheckpointTest, RejectsAFileThatIsNotACheckpoint) {
  Write("P6\n4 4\n255\n....");
  ExpectRejected("bad magic");
  ExpectRejected("not a zdepth checkpoint");
}

TEST_F(CheckpointTest, RejectsAMissingFile) { ExpectRejected("cannot open"); }

TEST_F(CheckpointTest, RejectsEveryTruncation) {
  SaveCheckpoint(path_, Sections(&depth_, &conf_, &adam_));
  const std::string bytes = Read();
  for (std::size_t len : {std::size_t(3), std::size_t(12), std::size_t(40), bytes.size() / 3, bytes.size() / 2,
                          bytes.size() - 9, bytes.size() - 1}) {
    Write(bytes.substr(0, len));
    SCOPED_TRACE(len);
    DepthNet<float> d(DepthNetConfig::Tiny());
    ConfidenceNet<float> c(ConfidenceNetConfig::Tiny());
    EXPECT_THROW(LoadCheckpoint(path_, Sections(&d, &c, nullptr)), CheckpointError);
  }
  Write(bytes.substr(0, bytes.size() / 2));
  ExpectRejected("truncated");
}

TEST_F(CheckpointTest, RejectsAFlippedByteAndTrailingBytes) {
  SaveCheckpoint(path_, Sections(&depth_, &conf_, &adam_));
  std::string bytes = Read();
  bytes[bytes.size() / 2] ^= 0x10;
  Write(bytes);
  ExpectRejected("hash mismatch");
  bytes[bytes.size() / 2] ^= 0x10;
  Write(bytes + "extra");
  ExpectRejected("hash mismatch");
}

TEST_F(CheckpointTest, RejectsAnotherFormatVersion) {
  SaveCheckpoint(path_, Sections(&depth_, &conf_, &adam_));
  std::string bytes = Read();
  bytes[8] = 3;  // the u32 after the 8-byte magic
  Write(bytes);
  ExpectRejected("format version 3");
}

TEST_F(CheckpointTest, RejectsAnotherArchitecture) {
  DepthNetConfig other = DepthNetConfig::Tiny();
  other.encoder_channels[3] = 7;
  DepthNet<float> d(other);
  std::vector<CheckpointSection> s = {{"depthnet", d.config().Describe(), &d.parameters(), nullptr},
                                      {"confidencenet", conf_.config().Describe(), &conf_.parameters(), nullptr}};
  SaveCheckpoint(path_, s);
  ExpectRejected("architecture mismatch");
}

TEST_F(CheckpointTest, RejectsMismatchingTensorsEvenUnderTheSameDescription) {
  // A file whose architecture string matches but whose tensors do not: a hand-made section.
  ParameterSet<float> p;
  for (const auto& e : depth_.parameters().entries()) {
    std::vector<int> shape = e.shape;
    if (e.name == "iconv2.weight") shape[1] += 1;
    p.Add(e.name, shape, e.fan_in, e.fan_out);
  }
  p.Allocate();
  std::vector<CheckpointSection> s = {{"depthnet", depth_.config().Describe(), &p, nullptr},
                                      {"confidencenet", conf_.config().Describe(), &conf_.parameters(), nullptr}};
  SaveCheckpoint(path_, s);
  ExpectRejected("does not match the network's 'iconv2.weight'");
}

TEST_F(CheckpointTest, RejectsResumingWithoutOptimizerState) {
  SaveCheckpoint(path_, Sections(&depth_, &conf_, nullptr));
  ExpectRejected("no optimizer state");
}

TEST_F(CheckpointTest, ReportsAnUnwritableDestination) {
  EXPECT_THROW(SaveCheckpoint((dir_ / "missing_dir" / "x.ckpt").string(), Sections(&depth_, &conf_, &adam_)),
               CheckpointError);
}

}  // namespace
}  // namespace zdepth::nn
