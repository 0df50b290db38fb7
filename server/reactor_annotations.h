// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// ThreadSanitizer annotations for the server's stream reactors.
//
// gRPC runs a reactor's reactions one after another, possibly on different
// threads, and orders them through its completion queue. Debian's gRPC is
// not built with ThreadSanitizer, so TSan cannot see that ordering and
// would report every member a reaction touches. Under TSan a stream tells
// it about the hand-off itself: a release just before each operation it
// starts (after its last member access: the operation's reaction may run
// on another thread at once), an acquire at the top of each reaction. A
// member touched outside that chain is still reported. Outside TSan both
// are nothing.

#ifndef HEADEYE_SERVER_REACTOR_ANNOTATIONS_H_
#define HEADEYE_SERVER_REACTOR_ANNOTATIONS_H_

#if defined(__SANITIZE_THREAD__)
extern "C" void __tsan_acquire(void* addr);
extern "C" void __tsan_release(void* addr);
#define HEADEYE_REACTION_BEGIN(p) __tsan_acquire(p)
#define HEADEYE_OPERATION_START(p) __tsan_release(p)
#else
#define HEADEYE_REACTION_BEGIN(p) (void)(p)
#define HEADEYE_OPERATION_START(p) (void)(p)
#endif

#endif  // HEADEYE_SERVER_REACTOR_ANNOTATIONS_H_
