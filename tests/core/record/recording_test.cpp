// The recording file (docs/recording.md): framing by hand, the CRC-32 check value, files cut by a
// crash (torn tail), corruption, orphan detection.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "pickline/record/recording.hpp"

namespace fs = std::filesystem;
using namespace pickline::record;

namespace {

fs::path tempFile(const std::string& stem) {
  static std::random_device rd;
  const fs::path dir = fs::temp_directory_path() / ("pickline-recording-test-" + std::to_string(rd()));
  fs::create_directories(dir);
  return dir / stem;
}

std::string readAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

Record received(std::uint16_t link, std::int64_t t, std::string data) {
  Record r;
  r.type = RecordType::Received;
  r.link = link;
  r.time_ns = t;
  r.request_ns = t - 5;
  r.sequence = 7;
  r.data = std::move(data);
  return r;
}

}  // namespace

TEST(Recording, Crc32CheckValue) {
  // The standard check value of CRC-32/ISO-HDLC for "123456789".
  EXPECT_EQ(crc32("123456789"), 0xCBF43926u);
  EXPECT_EQ(crc32(""), 0u);
}

TEST(Recording, FrameLayoutByHand) {
  Record r;
  r.type = RecordType::Sent;
  r.link = 0x0102;
  r.time_ns = 0x0A0B0C0D;
  r.request_ns = 0;
  r.sequence = 3;
  r.value = 9;
  r.data = "Hi";
  const std::string f = encode_record(r);
  ASSERT_EQ(f.size(), 4u + 28u + 2u + 4u);
  // length 30, little-endian
  EXPECT_EQ(static_cast<unsigned char>(f[0]), 30u);
  EXPECT_EQ(f[1], 0);
  EXPECT_EQ(f[4], 'S');
  EXPECT_EQ(static_cast<unsigned char>(f[5]), 0x02u);  // link low byte first
  EXPECT_EQ(static_cast<unsigned char>(f[6]), 0x01u);
  EXPECT_EQ(static_cast<unsigned char>(f[7]), 0x0Du);  // time low byte first
  EXPECT_EQ(static_cast<unsigned char>(f[10]), 0x0Au);
  EXPECT_EQ(static_cast<unsigned char>(f[23]), 3u);  // sequence at body offset 19
  EXPECT_EQ(static_cast<unsigned char>(f[31]), 9u);  // value at body offset 27
  EXPECT_EQ(f.substr(32, 2), "Hi");
  const std::uint32_t crc = crc32(std::string_view(f).substr(4, 30));
  EXPECT_EQ(static_cast<unsigned char>(f[34]), crc & 0xFFu);
  EXPECT_EQ(static_cast<unsigned char>(f[37]), crc >> 24);
}

TEST(Recording, WrittenRecordsReadBackAndCompleteWithEnd) {
  const fs::path p = tempFile("complete.plrec");
  RecordingWriter w;
  ASSERT_TRUE(w.open(p));
  Record h;
  h.type = RecordType::Header;
  h.data = R"({"format":"pickline-recording"})";
  w.append(h);
  Record n;
  n.type = RecordType::LinkName;
  n.link = 0;
  n.data = "dobot.feedback";
  w.append(n);
  w.append(received(0, 1'000'000'000, std::string("\x00\x01\xff", 3)));
  w.append(received(0, 3'500'000'000, "abc"));
  Record e;
  e.type = RecordType::End;
  e.value = 1;
  e.data = "{}\n";
  w.append(e);
  w.close();
  EXPECT_EQ(readAll(p).substr(0, 8), "PLREC001");
  Recording rec;
  ASSERT_EQ(read_recording(p, rec), ReadStatus::Ok);
  ASSERT_EQ(rec.records.size(), 5u);
  EXPECT_EQ(rec.records[2], received(0, 1'000'000'000, std::string("\x00\x01\xff", 3)));
  EXPECT_EQ(rec.end, ReadEnd::Clean);
  EXPECT_EQ(rec.link_names(), std::vector<std::string>{"dobot.feedback"});
  ASSERT_NE(rec.end_record(), nullptr);
  const RecordingCheck c = check_recording(p);
  EXPECT_EQ(c.state, RecordingState::Complete);
  EXPECT_DOUBLE_EQ(c.duration_s, 2.5);
  EXPECT_EQ(c.valid_bytes, c.file_bytes);
}

TEST(Recording, FileCutAnywhereKeepsEveryWholeRecordAndIsOrphaned) {
  const fs::path p = tempFile("full.plrec");
  RecordingWriter w;
  ASSERT_TRUE(w.open(p));
  std::vector<std::size_t> ends;  // file size after each record
  ends.push_back(8);
  for (int i = 0; i < 5; ++i) {
    const Record r = received(1, i * 1000, std::string(static_cast<std::size_t>(10 + i), 'x'));
    w.append(r);
    w.flush();
    ends.push_back(ends.back() + encode_record(r).size());
  }
  w.close();
  const std::string full = readAll(p);
  ASSERT_EQ(full.size(), ends.back());
  // Every cut between the magic and the end: the records wholly before the cut, nothing else.
  for (std::size_t cut = 8; cut < full.size(); ++cut) {
    const fs::path q = tempFile("cut.plrec");
    std::ofstream(q, std::ios::binary) << full.substr(0, cut);
    Recording rec;
    ASSERT_EQ(read_recording(q, rec), ReadStatus::Ok);
    std::size_t whole = 0;
    while (whole + 1 < ends.size() && ends[whole + 1] <= cut) ++whole;
    ASSERT_EQ(rec.records.size(), whole) << "cut at " << cut;
    EXPECT_EQ(rec.end, cut == ends[whole] ? ReadEnd::Clean : ReadEnd::Torn) << "cut at " << cut;
    EXPECT_EQ(rec.valid_bytes, ends[whole]);
    EXPECT_EQ(check_recording(q).state, RecordingState::Orphaned);
  }
}

TEST(Recording, CorruptedByteStopsTheReadAtTheRecordBefore) {
  const fs::path p = tempFile("corrupt.plrec");
  RecordingWriter w;
  ASSERT_TRUE(w.open(p));
  for (int i = 0; i < 3; ++i) w.append(received(0, i, "payload"));
  w.close();
  std::string bytes = readAll(p);
  const std::size_t frame = encode_record(received(0, 0, "payload")).size();
  bytes[8 + frame + 20] ^= 0x40;  // inside the second record's body
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
  Recording rec;
  ASSERT_EQ(read_recording(p, rec), ReadStatus::Ok);
  EXPECT_EQ(rec.records.size(), 1u);
  EXPECT_EQ(rec.end, ReadEnd::Corrupt);
}

TEST(Recording, NotARecordingAndMissingFile) {
  const fs::path p = tempFile("other.plrec");
  std::ofstream(p) << "SQLite format 3";
  Recording rec;
  std::string why;
  EXPECT_EQ(read_recording(p, rec, &why), ReadStatus::NotARecording);
  EXPECT_NE(why.find("PLREC001"), std::string::npos);
  EXPECT_EQ(read_recording(p.string() + ".missing", rec, &why), ReadStatus::CannotOpen);
  EXPECT_EQ(check_recording(p).state, RecordingState::NotARecording);
}

TEST(Recording, FindsTheOrphanedRecordingsOfADirectory) {
  const fs::path dir = tempFile("dir");
  fs::create_directories(dir);
  auto make = [&](const char* name, bool end) {
    RecordingWriter w;
    ASSERT_TRUE(w.open(dir / name));
    w.append(received(0, 1, "x"));
    if (end) {
      Record e;
      e.type = RecordType::End;
      w.append(e);
    }
    w.close();
  };
  make("a.plrec", true);
  make("b.plrec", false);
  make("c.plrec", false);
  make("d.other", false);
  const auto orphans = find_orphaned_recordings(dir);
  ASSERT_EQ(orphans.size(), 2u);
  EXPECT_EQ(orphans[0].filename(), "b.plrec");
  EXPECT_EQ(orphans[1].filename(), "c.plrec");
}
