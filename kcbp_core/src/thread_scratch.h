// Per-thread scratch memory for the queries (which run concurrently, each on its own thread's),
// reached through one call per query. Not installed.
//
// Why a function: a thread_local used directly in a loop of a shared library (the plugin, the
// Python module) costs a __tls_get_addr call at many of its uses, and GCC even propagates the
// thread_local's address into callees (measured: 3% of nut_bolt's step). Behind a call that is
// not inlined, the query holds a plain reference.
#pragma once

namespace kcbp::detail {

template <class T>
[[gnu::noinline]] T& thread_scratch() {
  thread_local T scratch;
  return scratch;
}

}  // namespace kcbp::detail
