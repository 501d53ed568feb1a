#include "frontend/sdk_prelude.hpp"

namespace threefold::model {

// Included before the user's file. It maps the SDK's channel dialect onto plain OpenCL C 2.0 that
// clang compiles: a channel is a program-scope __global variable of its payload type, annotated
// so the front end finds it (its address is its identity, an array of channels is an array);
// the channel built-ins become calls that name the channel, the payload and its size, which
// lower_channel_calls turns into typed channel operations. `(void)0, (ch)` drops the
// channel's address space from __typeof__ so the temporary is a private variable.
const char* const sdk_prelude_text = R"PRELUDE(
#define INTELFPGA_CL 1
#define channel __attribute__((annotate("threefold.channel"))) __global

void __tf_channel_read(const __global void* ch, void* value, uint bytes);
bool __tf_channel_read_nb(const __global void* ch, void* value, uint bytes);
void __tf_channel_write(const __global void* ch, const void* value, uint bytes);
bool __tf_channel_write_nb(const __global void* ch, const void* value, uint bytes);
uint __tf_compute_id(uint dimension);

#define read_channel_intel(ch)                                              \
  ({                                                                        \
    __typeof__((void)0, (ch)) __tf_value;                                   \
    __tf_channel_read(&(ch), &__tf_value, (uint)sizeof(__tf_value));        \
    __tf_value;                                                             \
  })
#define read_channel_nb_intel(ch, valid)                                            \
  ({                                                                                \
    __typeof__((void)0, (ch)) __tf_value;                                           \
    *(valid) = __tf_channel_read_nb(&(ch), &__tf_value, (uint)sizeof(__tf_value));  \
    __tf_value;                                                                     \
  })
#define write_channel_intel(ch, data)                                       \
  ({                                                                        \
    __typeof__((void)0, (ch)) __tf_value = (data);                          \
    __tf_channel_write(&(ch), &__tf_value, (uint)sizeof(__tf_value));       \
  })
#define write_channel_nb_intel(ch, data)                                    \
  ({                                                                        \
    __typeof__((void)0, (ch)) __tf_value = (data);                          \
    __tf_channel_write_nb(&(ch), &__tf_value, (uint)sizeof(__tf_value));    \
  })
#define read_channel_altera read_channel_intel
#define read_channel_nb_altera read_channel_nb_intel
#define write_channel_altera write_channel_intel
#define write_channel_nb_altera write_channel_nb_intel
#define get_compute_id __tf_compute_id
)PRELUDE";

const char* const sdk_prelude_name = "threefold_sdk_prelude.h";

}  // namespace threefold::model
