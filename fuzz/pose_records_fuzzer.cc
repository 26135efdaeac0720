// Fuzzes poses.jsonl / groundtruth.jsonl: ReadPoseRecords, and writes back what it read (the
// writer must accept every record the reader accepts).
#include "fuzz_util.h"
#include "mbtrack/io/pose_records.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  const std::string path = (mbtrack::fuzz::ScratchDir() / "poses.jsonl").string();
  mbtrack::fuzz::WriteInput(path, data, size);
  std::vector<mbtrack::PoseRecord> records;
  mbtrack::fuzz::ExpectCleanFailure(path, [&] { records = mbtrack::ReadPoseRecords(path); });
  for (const mbtrack::PoseRecord& r : records) (void)mbtrack::PoseRecordToJson(r).dump();
  return 0;
}
