/* Bump allocator over a buffer the caller owns (a static array on a board).
 *
 * Modules never allocate: they take their variable-size storage from an arena.
 * Each module offers *_bytes(params), an upper bound on what its init takes
 * (including alignment padding), so a caller can size the buffer up front. */
#ifndef IDRA_ARENA_H
#define IDRA_ARENA_H

#include <stddef.h>
#include <stdint.h>

#include "idra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Default alignment of module storage: enough for int64_t, double and SIMD loads. */
#ifndef IDRA_ARENA_ALIGN
#define IDRA_ARENA_ALIGN 16u
#endif

/* An arena: base and size are the caller's buffer; used grows with each
 * alloc. A split arena (idra_arena_init_split) continues in a second buffer,
 * next: its bytes count as if they followed the first buffer's, so used
 * (and a mark) is one position over both. */
typedef struct idra_arena {
  uint8_t *base;    /* caller's buffer (not owned) */
  size_t size;      /* bytes in the buffer */
  size_t used;      /* bytes handed out so far, including padding; above size once in next */
  uint8_t *next;    /* the second buffer of a split arena (not owned), or NULL */
  size_t next_size; /* bytes in next */
} idra_arena;

/* A position in an arena, for scratch use: mark, allocate, reset to the mark. */
typedef size_t idra_arena_mark_t;

/* Starts an empty arena over buf[0..size). buf may be NULL only if size is 0. */
int idra_arena_init(idra_arena *a, void *buf, size_t size) IDRA_MUST_CHECK;

/* Starts an empty arena over two buffers, as over buf[0..size) followed by
 * next[0..next_size): allocations come from buf until one does not fit,
 * then from next (what buf had left stays unused, unless a reset returns
 * before it). For memory in two pieces, such as an STM32F4's 128 KiB SRAM
 * and 64 KiB core-coupled RAM: one agent's storage can span both. Either
 * buffer may be NULL only if its size is 0; IDRA_EINVAL if the sizes'
 * sum overflows. */
int idra_arena_init_split(idra_arena *a, void *buf, size_t size, void *next, size_t next_size) IDRA_MUST_CHECK;

/* Returns bytes aligned to align (a power of two, or 0 for IDRA_ARENA_ALIGN),
 * or NULL when the arena cannot hold them (the arena is then unchanged).
 * The memory is not cleared. A request of 0 bytes returns a valid pointer. */
void *idra_arena_alloc(idra_arena *a, size_t bytes, size_t align);

/* Like idra_arena_alloc, and zero-fills the bytes. */
void *idra_arena_zalloc(idra_arena *a, size_t bytes, size_t align);

/* The current fill level, to return to with idra_arena_reset. */
idra_arena_mark_t idra_arena_mark(const idra_arena *a);

/* Releases everything allocated since mark (mark must come from this arena). */
void idra_arena_reset(idra_arena *a, idra_arena_mark_t mark);

/* Bytes still free, ignoring future alignment padding (in both buffers of a
 * split arena: one request can take at most the larger part). */
size_t idra_arena_remaining(const idra_arena *a);

/* For *_bytes() functions: adds the worst case of one idra_arena_alloc(bytes,
 * align) to *total. Returns IDRA_ERANGE (and leaves *total alone) on size_t
 * overflow, so sizes computed from hostile parameters cannot wrap. */
int idra_arena_size_add(size_t *total, size_t bytes, size_t align) IDRA_MUST_CHECK;

/* Multiplies two counts for a size, failing with IDRA_ERANGE on overflow. */
int idra_size_mul(size_t *out, size_t a, size_t b) IDRA_MUST_CHECK;

#ifdef __cplusplus
}
#endif
#endif
