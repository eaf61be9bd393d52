#include "driver.h"

#include <malloc.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <future>
#include <mutex>
#include <set>
#include <thread>

#include "image_codec.h"
#include "spatialcot/core/image.h"

namespace spatialcot::datagen::internal {
namespace {

// Views drawn and written together: memory stays bounded (a batch's images are held until they
// are written in order), threads stay busy.
constexpr int64_t kViewsPerBatch = 64;

std::vector<ViewResult> RunBatch(const DriverSpec& spec, int64_t v0, int64_t v1, int64_t begin,
                                 int64_t end, int threads) {
  std::vector<ViewResult> results(static_cast<size_t>(v1 - v0));
  std::atomic<int64_t> next{v0};
  auto work = [&] {
    for (int64_t v = next++; v < v1; v = next++) {
      results[static_cast<size_t>(v - v0)] = spec.run_view(v, begin, end);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  return results;
}

struct Writers {
  LineWriter sharegpt;
  LineWriter llava;
  LineWriter truth;
  explicit Writers(const std::filesystem::path& dir)
      : sharegpt(dir / kShareGptFile), llava(dir / kLlavaFile), truth(dir / kTruthFile) {}
  int64_t bytes() const { return sharegpt.bytes() + llava.bytes() + truth.bytes(); }
  Status Close() {
    for (LineWriter* w : {&sharegpt, &llava, &truth}) SPATIALCOT_RETURN_IF_ERROR(w->Close());
    return Status();
  }
};

// A file of the staging folder, written in place: the folder is renamed into place whole at the
// end, so no file needs a rename of its own.
Status WriteStagedFile(const std::filesystem::path& path, const std::vector<uint8_t>& bytes) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return IoError("cannot open '" + path.string() + "' for writing");
  const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  if (std::fclose(f) != 0 || !ok) return IoError("cannot write '" + path.string() + "'");
  return Status();
}

// Writes one view's images and lines; counts them. `folders`: the folders made so far.
Status WriteView(const ViewResult& r, const std::filesystem::path& staging, Writers& w,
                 Counts& counts, DatasetSummary& summary, std::set<std::filesystem::path>& folders) {
  SPATIALCOT_RETURN_IF_ERROR(r.status);
  for (const auto& [form, n] : r.refused) counts.refused_by_form[form] += n;
  for (const auto& [reason, n] : r.leakage) counts.leakage_by_reason[reason] += n;
  for (const auto& [name, bytes] : r.images) {
    const std::filesystem::path path = staging / name;
    if (folders.insert(path.parent_path()).second) {
      std::error_code ec;
      std::filesystem::create_directories(path.parent_path(), ec);
    }
    SPATIALCOT_RETURN_IF_ERROR(WriteStagedFile(path, bytes));
    summary.bytes += static_cast<int64_t>(bytes.size());
  }
  for (const SampleRecord& s : r.samples) {
    w.sharegpt.Write(ShareGptLine(s));
    w.llava.Write(LlavaLine(s));
    w.truth.Write(TruthLine(s));
    counts.Add(s.form, s.yes, s.image);
  }
  return Status();
}

// Batch after batch, each batch's views made in parallel; a batch is written (in sample order)
// by one thread while the next batch is being made, so that no core waits for the disk.
Status WriteSamples(const DriverSpec& spec, const std::filesystem::path& staging,
                    const ProgressFn& progress, Counts& counts, DatasetSummary& summary) {
  const int threads = spec.threads > 0
                          ? spec.threads
                          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const int64_t begin = spec.shard.Begin(spec.n);
  const int64_t end = spec.shard.End(spec.n);
  const int64_t k = spec.samples_per_view;
  Writers w(staging);
  std::set<std::filesystem::path> folders;
  const int64_t v_first = begin / k;
  const int64_t v_end = end > begin ? (end - 1) / k + 1 : v_first;
  std::future<Status> writing;
  int64_t written = 0;  // samples of the batches whose writing has finished
  auto finish_writing = [&]() -> Status {
    if (!writing.valid()) return Status();
    SPATIALCOT_RETURN_IF_ERROR(writing.get());
    if (progress) progress(written, end - begin);
    return Status();
  };
  for (int64_t v0 = v_first; v0 < v_end; v0 += kViewsPerBatch) {
    const int64_t v1 = std::min(v_end, v0 + kViewsPerBatch);
    std::vector<ViewResult> batch = RunBatch(spec, v0, v1, begin, end, threads);
    SPATIALCOT_RETURN_IF_ERROR(finish_writing());
    written = std::min(end, v1 * k) - begin;
    writing = std::async(std::launch::async, [&, batch = std::move(batch)]() -> Status {
      for (const ViewResult& r : batch) {
        SPATIALCOT_RETURN_IF_ERROR(WriteView(r, staging, w, counts, summary, folders));
      }
      return Status();
    });
  }
  SPATIALCOT_RETURN_IF_ERROR(finish_writing());
  summary.bytes += w.bytes();
  return w.Close();
}

// Every view allocates and frees images of a megabyte or more on each thread. glibc gives the
// freed top of a heap (and every freed mmap chunk) back to the kernel and then faults the same
// pages in again, zeroed, for the next view: a quarter of the table's stage-2 time on the
// project's machine. Keep freed memory in the process (it is reused by the next view; the peak
// is unchanged) and take large buffers from the heaps. Process-wide and idempotent.
void KeepFreedMemory() {
  static std::once_flag once;
  std::call_once(once, [] {
    mallopt(M_MMAP_THRESHOLD, 32 << 20);  // the largest glibc takes (HEAP_MAX_SIZE / 2)
    mallopt(M_TRIM_THRESHOLD, 512 << 20);
  });
}

}  // namespace

Result<std::vector<uint8_t>> EncodeImage(ImageFormat format, int jpeg_quality,
                                         const ImageRgb8& rgb) {
  SPATIALCOT_ASSIGN_OR_RETURN(EncodedImage e, EncodeImageParts(format, jpeg_quality, rgb));
  return std::move(e.bytes);
}

Result<DatasetSummary> RunDriver(const DriverSpec& spec, const std::filesystem::path& out_dir,
                                 const ProgressFn& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  KeepFreedMemory();
  SPATIALCOT_RETURN_IF_ERROR(CheckOutputFolder(out_dir));
  SPATIALCOT_ASSIGN_OR_RETURN(const std::filesystem::path staging, MakeStagingFolder(out_dir));
  Counts counts;
  DatasetSummary summary;
  Status status = WriteSamples(spec, staging, progress, counts, summary);
  if (status.ok()) {
    const std::optional<Shard> shard =
        spec.shard.whole() ? std::nullopt : std::optional<Shard>(spec.shard);
    const Json manifest = Manifest(spec.options_json, counts, shard, spec.shard.Begin(spec.n),
                                   spec.shard.End(spec.n));
    status = WriteFileAtomic(staging / kManifestFile, Pretty(manifest));
    if (status.ok()) {
      status = WriteFileAtomic(staging / kDatasetInfoFile,
                               Pretty(DatasetInfo(spec.world, spec.options_json)));
    }
  }
  if (status.ok()) status = CommitStagingFolder(staging, out_dir);
  if (!status.ok()) {
    std::error_code ec;
    std::filesystem::remove_all(staging, ec);
    return status;
  }
  summary.samples = counts.samples;
  summary.images = static_cast<int64_t>(counts.images.size());
  summary.by_form = counts.by_form;
  summary.yes_by_form = counts.yes_by_form;
  summary.refused_by_form = counts.refused_by_form;
  summary.leakage_by_reason = counts.leakage_by_reason;
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return summary;
}

}  // namespace spatialcot::datagen::internal
