#include "io/stereo_source.hpp"

#include "io/open_reader.hpp"

namespace threefold {

StereoSource StereoSource::open_pair(const std::filesystem::path& left,
                                     const std::filesystem::path& right,
                                     const ReadOptions& options) {
  StereoSource source;
  source.readers_[0] = open_reader(left, options);
  source.readers_[1] = open_reader(right, options);
  source.has_ground_truth_ = source.readers_[0]->header().has_ground_truth;
  return source;
}

StereoSource StereoSource::open_single(const std::filesystem::path& path,
                                       const ReadOptions& options) {
  return from_single(open_reader(path, options));
}

StereoSource StereoSource::from_single(std::unique_ptr<EventReader> reader) {
  if (!reader->header().has_camera_column) {
    throw StreamError(reader->path(), {}, BadRecordKind::wrong_column_count,
                      "no camera column: give a left and a right file for stereo input");
  }
  StereoSource source;
  source.has_ground_truth_ = reader->header().has_ground_truth;
  source.readers_[0] = std::move(reader);
  return source;
}

StereoSource StereoSource::open(const std::vector<std::filesystem::path>& paths,
                                const ReadOptions& options) {
  if (paths.size() == 1) return open_single(paths[0], options);
  if (paths.size() == 2) return open_pair(paths[0], paths[1], options);
  throw std::invalid_argument("stereo input is one file with a camera column, or LEFT RIGHT");
}

std::vector<const EventReader*> StereoSource::readers() const {
  std::vector<const EventReader*> out;
  for (const auto& reader : readers_)
    if (reader) out.push_back(reader.get());
  return out;
}

std::optional<int> StereoSource::width() const { return readers_[0]->header().width; }
std::optional<int> StereoSource::height() const { return readers_[0]->header().height; }

void StereoSource::Pending::compact() {
  if (head == 0) return;
  events.erase(events.begin(), events.begin() + static_cast<ptrdiff_t>(head));
  if (!ground_truth.empty())
    ground_truth.erase(ground_truth.begin(), ground_truth.begin() + static_cast<ptrdiff_t>(head));
  head = 0;
}

void StereoSource::refill(Camera camera) {
  const bool single = !readers_[1];
  EventReader& reader = *readers_[single ? 0 : static_cast<size_t>(camera)];
  while (pending_[static_cast<size_t>(camera)].empty() &&
         !pending_[static_cast<size_t>(camera)].exhausted) {
    if (!reader.read(scratch_)) {
      if (single) {
        pending_[0].exhausted = pending_[1].exhausted = true;
      } else {
        pending_[static_cast<size_t>(camera)].exhausted = true;
      }
      return;
    }
    for (auto& pending : pending_) pending.compact();
    for (size_t i = 0; i < scratch_.events.size(); ++i) {
      Event e = scratch_.events[i];
      if (!single) e.camera = camera;
      Pending& target = pending_[static_cast<size_t>(e.camera)];
      target.events.push_back(e);
      if (!scratch_.ground_truth.empty()) target.ground_truth.push_back(scratch_.ground_truth[i]);
    }
  }
}

bool StereoSource::read(EventChunk& chunk, size_t max_events) {
  chunk.clear();
  while (chunk.events.size() < max_events) {
    for (Camera camera : {Camera::left, Camera::right})
      if (pending_[static_cast<size_t>(camera)].empty()) refill(camera);
    Pending& left = pending_[0];
    Pending& right = pending_[1];
    if (left.empty() && right.empty()) break;
    Pending* next = &left;
    if (left.empty() ||
        (!right.empty() && canonical_before(right.events[right.head], left.events[left.head]))) {
      next = &right;
    }
    chunk.events.push_back(next->events[next->head]);
    if (!next->ground_truth.empty()) chunk.ground_truth.push_back(next->ground_truth[next->head]);
    ++next->head;
  }
  return !chunk.events.empty();
}

}  // namespace threefold
