#include "idra/arena.h"

#include <string.h>

static int is_pow2(size_t x) { return x != 0 && (x & (x - 1)) == 0; }

int idra_arena_init(idra_arena *a, void *buf, size_t size) {
  if (!a || (!buf && size != 0)) return IDRA_EINVAL;
  a->base = (uint8_t *)buf;
  a->size = size;
  a->used = 0;
  return IDRA_OK;
}

void *idra_arena_alloc(idra_arena *a, size_t bytes, size_t align) {
  if (!a) return NULL;
  if (align == 0) align = IDRA_ARENA_ALIGN;
  if (!is_pow2(align)) return NULL;
  if (!a->base) return NULL;
  /* Align the absolute address, not the offset: the buffer itself may be
   * only byte-aligned. */
  uintptr_t start = (uintptr_t)a->base + a->used;
  size_t pad = (size_t)((align - (start & (align - 1))) & (align - 1));
  if (pad > a->size - a->used) return NULL;
  if (bytes > a->size - a->used - pad) return NULL;
  void *p = a->base + a->used + pad;
  a->used += pad + bytes;
  return p;
}

void *idra_arena_zalloc(idra_arena *a, size_t bytes, size_t align) {
  void *p = idra_arena_alloc(a, bytes, align);
  if (p && bytes) memset(p, 0, bytes);
  return p;
}

idra_arena_mark_t idra_arena_mark(const idra_arena *a) { return a ? a->used : 0; }

void idra_arena_reset(idra_arena *a, idra_arena_mark_t mark) {
  if (a && mark <= a->used) a->used = mark;
}

size_t idra_arena_remaining(const idra_arena *a) { return a ? a->size - a->used : 0; }

int idra_arena_size_add(size_t *total, size_t bytes, size_t align) {
  if (!total) return IDRA_EINVAL;
  if (align == 0) align = IDRA_ARENA_ALIGN;
  if (!is_pow2(align)) return IDRA_EINVAL;
  size_t worst = bytes + (align - 1);
  if (worst < bytes || *total + worst < *total) return IDRA_ERANGE;
  *total += worst;
  return IDRA_OK;
}

int idra_size_mul(size_t *out, size_t a, size_t b) {
  if (!out) return IDRA_EINVAL;
  if (a != 0 && b > (size_t)-1 / a) return IDRA_ERANGE;
  *out = a * b;
  return IDRA_OK;
}
