// AddressSanitizer builds only (make test-sanitize): corrects the stack-switch annotations of
// Debian's libsystemc 2.3.4, whose QuickThreads coroutines tell ASan about two kinds of switch
// wrongly:
//  - a switch back to the main coroutine announces a stack at address 0 of size 0 (the main
//    coroutine has no stack of its own), so ASan believes the thread's stack is empty;
//  - sc_cor_pkg_qt::abort, which ends a finished SC_THREAD and resumes the next coroutine,
//    announces nothing, so ASan goes on believing it runs on the dead thread's stack.
// Either way the next exception thrown on the main stack finds ASan unable to unpoison the frames
// it unwinds ("ASan is ignoring requested __asan_handle_no_return"), and the poison left behind
// is reported as a stack-buffer-overflow in code that is correct (the model's deadlock and fault
// reports rethrown after sc_start). The executable's definitions below come first in symbol
// lookup, ahead of libasan's and libsystemc's, and call through to them.
#include <dlfcn.h>
#include <pthread.h>

#include <cstddef>
#include <cstdio>
#include <cstdlib>

extern "C" void __sanitizer_start_switch_fiber(void** fake_stack_save, const void* bottom,
                                               size_t size);
extern "C" void __sanitizer_finish_switch_fiber(void* fake_stack_save, const void** bottom_old,
                                                size_t* size_old);

namespace sc_core {
class sc_cor;
// Only the member this file replaces; the class is libsystemc's (its header is not installed).
class sc_cor_pkg_qt {
 public:
  void abort(sc_cor* next_cor);
};
}  // namespace sc_core

namespace {

struct StackExtent {
  const void* bottom = nullptr;
  size_t size_bytes = 0;
};

// Once per thread: for the main thread glibc reads /proc/self/maps, and the model switches back
// to its main coroutine every simulated cycle.
StackExtent find_this_thread_stack() {
  StackExtent extent;
  pthread_attr_t attributes;
  if (pthread_getattr_np(pthread_self(), &attributes) != 0) return extent;
  void* bottom = nullptr;
  size_t size_bytes = 0;
  if (pthread_attr_getstack(&attributes, &bottom, &size_bytes) == 0) extent = {bottom, size_bytes};
  pthread_attr_destroy(&attributes);
  return extent;
}

StackExtent this_thread_stack() {
  thread_local const StackExtent extent = find_this_thread_stack();
  return extent;
}

// The fields of libsystemc's sc_cor_qt, in its order: a vtable pointer (sc_cor is polymorphic),
// then m_stack_size, m_stack, m_sp, m_pkg. m_pkg pointing back at the package checks the layout;
// the main coroutine (a static of libsystemc's) has no stack and no package.
struct QuickThreadsCoroutine {
  void* vtable;
  size_t stack_size_bytes;
  void* stack;
  void* stack_pointer;
  const sc_core::sc_cor_pkg_qt* package;
};

template <typename Function>
Function next_definition(const char* symbol) {
  return reinterpret_cast<Function>(dlsym(RTLD_NEXT, symbol));
}

}  // namespace

extern "C" void __sanitizer_start_switch_fiber(void** fake_stack_save, const void* bottom,
                                               size_t size) {
  using Start = void (*)(void**, const void*, size_t);
  static const Start asan_start = next_definition<Start>("__sanitizer_start_switch_fiber");
  if (bottom == nullptr) {
    const StackExtent main_stack = this_thread_stack();
    bottom = main_stack.bottom;
    size = main_stack.size_bytes;
  }
  if (asan_start != nullptr) asan_start(fake_stack_save, bottom, size);
}

void sc_core::sc_cor_pkg_qt::abort(sc_cor* next_cor) {
  using Abort = void (*)(sc_cor_pkg_qt*, sc_cor*);
  static const Abort systemc_abort =
      next_definition<Abort>("_ZN7sc_core13sc_cor_pkg_qt5abortEPNS_6sc_corE");
  const auto* next = reinterpret_cast<const QuickThreadsCoroutine*>(next_cor);
  const bool main_coroutine = next->package == nullptr && next->stack == nullptr;
  if (next->package == this || main_coroutine) {
    // The switch completes inside libsystemc with nothing of ours left to run on this stack,
    // so it is announced and finished here; sc_cor_qt_aborthelp announces nothing itself.
    __sanitizer_start_switch_fiber(nullptr, next->stack, next->stack_size_bytes);
    __sanitizer_finish_switch_fiber(nullptr, nullptr, nullptr);
  } else {
    static bool warned = false;
    if (!warned)
      std::fprintf(stderr,
                   "threefold: libsystemc's coroutine layout is not the one "
                   "model/cycle/systemc_asan_fibers.cpp expects; stack switches at thread "
                   "exit are not announced to AddressSanitizer\n");
    warned = true;
  }
  if (systemc_abort == nullptr) {
    std::fprintf(stderr, "threefold: sc_cor_pkg_qt::abort not found in libsystemc\n");
    std::abort();
  }
  systemc_abort(this, next_cor);
}
