#include "idra/arena.h"

#include <string.h>

static int is_pow2(size_t x) { return x != 0 && (x & (x - 1)) == 0; }

int idra_arena_init(idra_arena *a, void *buf, size_t size) { return idra_arena_init_split(a, buf, size, NULL, 0); }

int idra_arena_init_split(idra_arena *a, void *buf, size_t size, void *next, size_t next_size) {
  if (!a || (!buf && size != 0) || (!next && next_size != 0) || size > SIZE_MAX - next_size) return IDRA_EINVAL;
  a->base = (uint8_t *)buf;
  a->size = size;
  a->used = 0;
  a->next = (uint8_t *)next;
  a->next_size = next_size;
  return IDRA_OK;
}

/* bytes at *used in buf[0..size), aligned, or NULL (then *used unchanged). */
static void *buffer_alloc(uint8_t *buf, size_t size, size_t *used, size_t bytes, size_t align) {
  if (!buf) return NULL;
  /* Align the absolute address, not the offset: the buffer itself may be
   * only byte-aligned. */
  uintptr_t start = (uintptr_t)buf + *used;
  size_t pad = (size_t)((align - (start & (align - 1))) & (align - 1));
  if (pad > size - *used) return NULL;
  if (bytes > size - *used - pad) return NULL;
  void *p = buf + *used + pad;
  *used += pad + bytes;
  return p;
}

void *idra_arena_alloc(idra_arena *a, size_t bytes, size_t align) {
  if (!a) return NULL;
  if (align == 0) align = IDRA_ARENA_ALIGN;
  if (!is_pow2(align)) return NULL;
  if (a->used < a->size || !a->next) {
    void *p = buffer_alloc(a->base, a->size, &a->used, bytes, align);
    if (p || !a->next) return p;
  }
  /* in next: the positions past size */
  size_t off = a->used > a->size ? a->used - a->size : 0;
  void *p = buffer_alloc(a->next, a->next_size, &off, bytes, align);
  if (p) a->used = a->size + off;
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

size_t idra_arena_remaining(const idra_arena *a) {
  if (!a) return 0;
  size_t first = a->used < a->size ? a->size - a->used : 0;
  return first + a->next_size - (a->used > a->size ? a->used - a->size : 0);
}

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
