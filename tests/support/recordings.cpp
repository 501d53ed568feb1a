#include "support/recordings.hpp"

namespace threefold::test {

bool load_named_recording(const std::string& name, StereoRecording& out) {
  if (name == "scene") {
    const auto dir = binary_dir() / "scene";
    out = load_stereo_recording({dir / "left.dat", dir / "right.dat"}, {});
    return true;
  }
  const auto streams = streams_dir();
  if (streams.empty()) return false;
  ReadOptions options;
  options.width = options.height = 128;
  if (name == "nstlogo") {
    options.left_camera_id = 1;
    out = load_stereo_recording({streams / "nstlogo_disp12-8-3.stereo.txt"}, options);
  } else if (name == "moving_persons") {
    options.one_based = true;
    out = load_stereo_recording({streams / "moving_persons.stereo.txt"}, options);
  } else {
    return false;
  }
  return true;
}

}  // namespace threefold::test
