#pragma once
// The header the SDK front end includes before a user's kernel file (never a file users see).
namespace threefold::model {

extern const char* const sdk_prelude_text;
extern const char* const sdk_prelude_name;

// The calls the prelude's channel built-ins expand to, before lower_channel_calls types them.
inline constexpr const char* prelude_channel_read = "__tf_channel_read";
inline constexpr const char* prelude_channel_read_nb = "__tf_channel_read_nb";
inline constexpr const char* prelude_channel_write = "__tf_channel_write";
inline constexpr const char* prelude_channel_write_nb = "__tf_channel_write_nb";
inline constexpr const char* prelude_compute_id = "__tf_compute_id";

}  // namespace threefold::model
