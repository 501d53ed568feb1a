#include "io/event_reader.hpp"

namespace threefold {

void EventReader::bad_record(FileLocation where, BadRecordKind kind, const std::string& reason) {
  StreamError error(source_.path(), where, kind, reason);
  if (!options_.skip_bad) throw error;
  bad_records_.record(error);
}

void EventReader::apply_geometry_options() {
  if (options_.width && options_.height) {
    header_.width = options_.width;
    header_.height = options_.height;
    header_.geometry_source = "option";
  }
}

}  // namespace threefold
