#include "idra/persist.h"

#include <string.h>

#include "idra/crc32.h"

#define MAGIC IDRA_PERSIST_FOURCC('I', 'D', 'R', 'S')
#define ORIGIN_PAYLOAD (IDRA_PERSIST_ORIGIN_BYTES - IDRA_PERSIST_CHUNK_HEADER_BYTES)

/* ---- little-endian encoding ---------------------------------------------- */

static void put_le(uint8_t *p, uint64_t v, int n) {
  for (int i = 0; i < n; i++) p[i] = (uint8_t)(v >> (8 * i));
}
static uint64_t get_le(const uint8_t *p, int n) {
  uint64_t v = 0;
  for (int i = 0; i < n; i++) v |= (uint64_t)p[i] << (8 * i);
  return v;
}

static uint32_t s_bits(idra_s v) {
#if IDRA_SCALAR_FIXED
  return (uint32_t)v;
#else
  uint32_t u;
  memcpy(&u, &v, 4);
  return u;
#endif
}
static idra_s s_from_bits(uint32_t u) {
#if IDRA_SCALAR_FIXED
  return (idra_s)(u >= 0x80000000u ? -(int32_t)(~u) - 1 : (int32_t)u);
#else
  float f;
  memcpy(&f, &u, 4);
  return f;
#endif
}
static uint64_t acc_bits(idra_acc v) {
#if IDRA_SCALAR_FIXED
  return (uint64_t)v;
#else
  uint64_t u;
  memcpy(&u, &v, 8);
  return u;
#endif
}
static idra_acc acc_from_bits(uint64_t u) {
#if IDRA_SCALAR_FIXED
  return u >= 0x8000000000000000u ? -(int64_t)(~u) - 1 : (int64_t)u;
#else
  double d;
  memcpy(&d, &u, 8);
  return d;
#endif
}

/* ---- writer --------------------------------------------------------------- */

int idra_persist_writer_init(idra_persist_writer *w, void *buf, size_t cap) {
  if (!w || (!buf && cap)) return IDRA_EINVAL;
  memset(w, 0, sizeof *w);
  w->buf = buf;
  w->cap = cap;
  w->chunk_start = SIZE_MAX;
  w->len = IDRA_PERSIST_HEADER_BYTES;
  if (cap < IDRA_PERSIST_HEADER_BYTES) w->err = IDRA_ENOMEM;
  return IDRA_OK;
}

static uint8_t *reserve(idra_persist_writer *w, size_t n) {
  if (!w || w->err) return NULL;
  if (w->chunk_start == SIZE_MAX) {
    w->err = IDRA_ESTATE;
    return NULL;
  }
  if (n > w->cap - w->len) {
    w->err = IDRA_ENOMEM;
    return NULL;
  }
  uint8_t *p = w->buf + w->len;
  w->len += n;
  return p;
}

void idra_persist_chunk_begin(idra_persist_writer *w, uint32_t type, uint32_t index) {
  if (!w || w->err) return;
  if (w->chunk_start != SIZE_MAX) {
    w->err = IDRA_ESTATE;
    return;
  }
  w->chunk_start = w->len;
  uint8_t *p = reserve(w, IDRA_PERSIST_CHUNK_HEADER_BYTES);
  if (!p) return;
  put_le(p, type, 4);
  put_le(p + 4, index, 4);
  put_le(p + 8, 0, 4);
}

void idra_persist_put_u32(idra_persist_writer *w, uint32_t v) {
  uint8_t *p = reserve(w, 4);
  if (p) put_le(p, v, 4);
}
void idra_persist_put_u64(idra_persist_writer *w, uint64_t v) {
  uint8_t *p = reserve(w, 8);
  if (p) put_le(p, v, 8);
}
void idra_persist_put_s(idra_persist_writer *w, const idra_s *v, size_t n) {
  if (n > SIZE_MAX / 4) n = SIZE_MAX / 4;
  uint8_t *p = reserve(w, 4 * n);
  if (p)
    for (size_t i = 0; i < n; i++) put_le(p + 4 * i, s_bits(v[i]), 4);
}
void idra_persist_put_acc(idra_persist_writer *w, const idra_acc *v, size_t n) {
  if (n > SIZE_MAX / 8) n = SIZE_MAX / 8;
  uint8_t *p = reserve(w, 8 * n);
  if (p)
    for (size_t i = 0; i < n; i++) put_le(p + 8 * i, acc_bits(v[i]), 8);
}
void idra_persist_put_bytes(idra_persist_writer *w, const void *v, size_t n) {
  uint8_t *p = reserve(w, n);
  if (p && n) memcpy(p, v, n);
}

void idra_persist_chunk_end(idra_persist_writer *w) {
  if (!w || w->err) return;
  if (w->chunk_start == SIZE_MAX) {
    w->err = IDRA_ESTATE;
    return;
  }
  size_t payload = w->len - w->chunk_start - IDRA_PERSIST_CHUNK_HEADER_BYTES;
  if (payload > UINT32_MAX - 3) {
    w->err = IDRA_ERANGE;
    return;
  }
  uint8_t *pad = reserve(w, (4 - payload % 4) % 4);
  if (!pad) return;
  memset(pad, 0, (4 - payload % 4) % 4);
  put_le(w->buf + w->chunk_start + 8, payload, 4);
  w->chunk_start = SIZE_MAX;
  w->chunks++;
}

void idra_persist_put_origin(idra_persist_writer *w, const idra_persist_origin *origin) {
  if (!w || w->err) return;
  if (!origin) {
    w->err = IDRA_EINVAL;
    return;
  }
  idra_persist_chunk_begin(w, IDRA_PERSIST_ORIGIN, 0);
  idra_persist_put_u64(w, origin->config_hash);
  idra_persist_put_u32(w, IDRA_VERSION);
  idra_persist_put_bytes(w, origin->tag, IDRA_PERSIST_TAG_BYTES);
  idra_persist_chunk_end(w);
}

static uint32_t blob_crc(const uint8_t *b, size_t len) {
  return idra_crc32(idra_crc32(0, b, 16), b + IDRA_PERSIST_HEADER_BYTES, len - IDRA_PERSIST_HEADER_BYTES);
}

int idra_persist_writer_finish(idra_persist_writer *w, size_t *len) {
  if (!w) return IDRA_EINVAL;
  if (!w->err && w->chunk_start != SIZE_MAX) w->err = IDRA_ESTATE;
  if (!w->err && w->len > UINT32_MAX) w->err = IDRA_ERANGE;
  if (w->err) return w->err;
  uint8_t *b = w->buf;
  put_le(b, MAGIC, 4);
  put_le(b + 4, IDRA_PERSIST_VERSION, 2);
  b[6] = (uint8_t)IDRA_PERSIST_SCALAR_KIND;
  b[7] = 0;
  put_le(b + 8, w->len, 4);
  put_le(b + 12, w->chunks, 4);
  put_le(b + 16, blob_crc(b, w->len), 4);
  if (len) *len = w->len;
  return IDRA_OK;
}

/* ---- reader --------------------------------------------------------------- */

/* Walks the chunk framing; *at receives the offset of chunk `want` (when < count). */
static int walk_chunks(const uint8_t *b, size_t len, uint32_t count, uint32_t want, size_t *at) {
  size_t pos = IDRA_PERSIST_HEADER_BYTES;
  for (uint32_t i = 0; i < count; i++) {
    if (len - pos < IDRA_PERSIST_CHUNK_HEADER_BYTES) return IDRA_ECORRUPT;
    uint64_t payload = get_le(b + pos + 8, 4);
    uint64_t padded = payload + (4 - payload % 4) % 4;
    if (padded > len - pos - IDRA_PERSIST_CHUNK_HEADER_BYTES) return IDRA_ECORRUPT;
    for (uint64_t k = payload; k < padded; k++)
      if (b[pos + IDRA_PERSIST_CHUNK_HEADER_BYTES + k]) return IDRA_ECORRUPT;
    if (i == want && at) *at = pos;
    pos += IDRA_PERSIST_CHUNK_HEADER_BYTES + (size_t)padded;
  }
  return pos == len ? IDRA_OK : IDRA_ECORRUPT;
}

/* The first chunk of this type and index in framing already checked by
 * walk_chunks; *at receives its offset. 0 when there is none. */
static int find_chunk(const uint8_t *b, uint32_t count, uint32_t type, uint32_t index, size_t *at) {
  size_t pos = IDRA_PERSIST_HEADER_BYTES;
  for (uint32_t i = 0; i < count; i++) {
    size_t payload = (size_t)get_le(b + pos + 8, 4);
    if (get_le(b + pos, 4) == type && get_le(b + pos + 4, 4) == index) {
      *at = pos;
      return 1;
    }
    pos += IDRA_PERSIST_CHUNK_HEADER_BYTES + payload + (4 - payload % 4) % 4;
  }
  return 0;
}

static int peek_fault(idra_persist_info *info, idra_persist_fault fault) {
  info->fault = fault;
  return fault == IDRA_PERSIST_FAULT_VERSION || fault == IDRA_PERSIST_FAULT_SCALAR ? IDRA_EMISMATCH : IDRA_ECORRUPT;
}

int idra_persist_peek(const void *buf, size_t buf_len, idra_persist_info *info) {
  if (!info) return IDRA_EINVAL;
  memset(info, 0, sizeof *info);
  if (!buf) return IDRA_EINVAL;
  const uint8_t *b = buf;
  if (buf_len < 4 || get_le(b, 4) != MAGIC) return peek_fault(info, IDRA_PERSIST_FAULT_MAGIC);
  if (buf_len < IDRA_PERSIST_HEADER_BYTES) return peek_fault(info, IDRA_PERSIST_FAULT_TRUNCATED);
  info->has_header = 1;
  info->version = (uint32_t)get_le(b + 4, 2);
  info->scalar_kind = b[6];
  info->len = (uint32_t)get_le(b + 8, 4);
  info->chunks = (uint32_t)get_le(b + 12, 4);
  const size_t len = info->len;
  if (len < IDRA_PERSIST_HEADER_BYTES || len % 4 || b[7] != 0) return peek_fault(info, IDRA_PERSIST_FAULT_HEADER);
  if (len > buf_len) return peek_fault(info, IDRA_PERSIST_FAULT_TRUNCATED);
#ifndef IDRA_PERSIST_NO_CRC
  if (get_le(b + 16, 4) != blob_crc(b, len)) return peek_fault(info, IDRA_PERSIST_FAULT_CRC);
#endif
  if (info->version != IDRA_PERSIST_VERSION) return peek_fault(info, IDRA_PERSIST_FAULT_VERSION);
  if (walk_chunks(b, len, info->chunks, UINT32_MAX, NULL) != IDRA_OK) return peek_fault(info, IDRA_PERSIST_FAULT_CHUNKS);
  size_t at = 0;
  if (find_chunk(b, info->chunks, IDRA_PERSIST_ORIGIN, 0, &at)) {
    const uint8_t *p = b + at + IDRA_PERSIST_CHUNK_HEADER_BYTES;
    if (get_le(b + at + 8, 4) != ORIGIN_PAYLOAD) return peek_fault(info, IDRA_PERSIST_FAULT_ORIGIN);
    info->has_origin = 1;
    info->origin.config_hash = get_le(p, 8);
    info->lib_version = (uint32_t)get_le(p + 8, 4);
    memcpy(info->origin.tag, p + 12, IDRA_PERSIST_TAG_BYTES);
  }
  if (info->scalar_kind != IDRA_PERSIST_SCALAR_KIND) return peek_fault(info, IDRA_PERSIST_FAULT_SCALAR);
  return IDRA_OK;
}

const char *idra_persist_fault_name(idra_persist_fault fault) {
  switch (fault) {
    case IDRA_PERSIST_FAULT_NONE: return "no fault";
    case IDRA_PERSIST_FAULT_MAGIC: return "bad magic";
    case IDRA_PERSIST_FAULT_TRUNCATED: return "truncated";
    case IDRA_PERSIST_FAULT_HEADER: return "malformed header";
    case IDRA_PERSIST_FAULT_CRC: return "CRC-32 mismatch";
    case IDRA_PERSIST_FAULT_VERSION: return "other format version";
    case IDRA_PERSIST_FAULT_CHUNKS: return "malformed chunk framing";
    case IDRA_PERSIST_FAULT_ORIGIN: return "malformed origin chunk";
    case IDRA_PERSIST_FAULT_SCALAR: return "other scalar build";
  }
  return "unknown fault";
}

int idra_persist_reader_init(idra_persist_reader *r, const void *buf, size_t buf_len) {
  if (!r || !buf) return IDRA_EINVAL;
  memset(r, 0, sizeof *r);
  idra_persist_info info;
  int rc = idra_persist_peek(buf, buf_len, &info);
  if (rc != IDRA_OK) return rc;
  r->buf = buf;
  r->len = info.len;
  r->chunks = info.chunks;
  return IDRA_OK;
}

int idra_persist_chunk_at(const idra_persist_reader *r, uint32_t i, idra_persist_chunk *c) {
  if (!r || !c || !r->buf) return IDRA_EINVAL;
  if (i >= r->chunks) return IDRA_ECORRUPT;
  size_t at = 0;
  if (walk_chunks(r->buf, r->len, r->chunks, i, &at) != IDRA_OK) return IDRA_ECORRUPT;
  const uint8_t *h = r->buf + at;
  c->type = (uint32_t)get_le(h, 4);
  c->index = (uint32_t)get_le(h + 4, 4);
  c->len = (size_t)get_le(h + 8, 4);
  c->data = h + IDRA_PERSIST_CHUNK_HEADER_BYTES;
  c->pos = 0;
  c->err = IDRA_OK;
  return IDRA_OK;
}

int idra_persist_find(const idra_persist_reader *r, uint32_t type, uint32_t index, idra_persist_chunk *c) {
  if (!r || !c || !r->buf) return IDRA_EINVAL;
  size_t at = 0; /* framing was checked by reader_init */
  if (!find_chunk(r->buf, r->chunks, type, index, &at)) return IDRA_ECORRUPT;
  c->type = type;
  c->index = index;
  c->len = (size_t)get_le(r->buf + at + 8, 4);
  c->data = r->buf + at + IDRA_PERSIST_CHUNK_HEADER_BYTES;
  c->pos = 0;
  c->err = IDRA_OK;
  return IDRA_OK;
}

static const uint8_t *take(idra_persist_chunk *c, size_t n) {
  if (c->err || n > c->len - c->pos) {
    c->err = IDRA_ECORRUPT;
    return NULL;
  }
  const uint8_t *p = c->data + c->pos;
  c->pos += n;
  return p;
}

uint32_t idra_persist_get_u32(idra_persist_chunk *c) {
  const uint8_t *p = take(c, 4);
  return p ? (uint32_t)get_le(p, 4) : 0;
}
uint64_t idra_persist_get_u64(idra_persist_chunk *c) {
  const uint8_t *p = take(c, 8);
  return p ? get_le(p, 8) : 0;
}
void idra_persist_get_s(idra_persist_chunk *c, idra_s *out, size_t n) {
  const uint8_t *p = n <= SIZE_MAX / 4 ? take(c, 4 * n) : (c->err = IDRA_ECORRUPT, NULL);
  if (out)
    for (size_t i = 0; i < n; i++) out[i] = p ? s_from_bits((uint32_t)get_le(p + 4 * i, 4)) : 0;
}
void idra_persist_get_acc(idra_persist_chunk *c, idra_acc *out, size_t n) {
  const uint8_t *p = n <= SIZE_MAX / 8 ? take(c, 8 * n) : (c->err = IDRA_ECORRUPT, NULL);
  if (out)
    for (size_t i = 0; i < n; i++) out[i] = p ? acc_from_bits(get_le(p + 8 * i, 8)) : 0;
}
size_t idra_persist_remaining(const idra_persist_chunk *c) { return c->err ? 0 : c->len - c->pos; }

/* ---- the network's chunks ------------------------------------------------- */

/* An untrained module with samples in training storage saves them, so a
 * training cut short resumes where it stopped. */
static int im_saves_samples(const idra_im *im) {
  return im->phase != IDRA_IM_TRAINED && im->samples && im->collected > 0;
}

static size_t im_payload_bytes(const idra_im *im) {
  if (im_saves_samples(im)) return 4 + 4 + 4 * (size_t)im->collected * im->params.input_dim;
  if (im->phase != IDRA_IM_TRAINED) return 4;
  size_t k = im->ica.n_components, d = im->ica.dim, c = im->kmeans.count;
  return 4 + 4 + 4 * d + 4 * k * d + 4 * k + 8 * k + 4 + 4 * c + 8 * c * k + 4 + 4 * im->ontogenetic.count;
}

size_t idra_net_save_bytes(const idra_net *net) {
  if (!net) return 0;
  size_t total = IDRA_PERSIST_CHUNK_HEADER_BYTES + 4 + 16 * (size_t)net->n_modules;
  for (uint32_t i = 0; i < net->n_modules; i++) {
    size_t p = im_payload_bytes(&net->modules[i]);
    total += IDRA_PERSIST_CHUNK_HEADER_BYTES + p + (4 - p % 4) % 4;
  }
  return total;
}

size_t idra_net_blob_bytes(const idra_net *net) { return net ? IDRA_PERSIST_HEADER_BYTES + idra_net_save_bytes(net) : 0; }

static void put_sum(idra_persist_writer *w, const idra_kmeans_sum *v, size_t n) {
  for (size_t i = 0; i < n; i++) {
#if IDRA_SCALAR_FIXED
    idra_persist_put_u64(w, (uint64_t)v[i]);
#else
    uint64_t u;
    memcpy(&u, &v[i], 8);
    idra_persist_put_u64(w, u);
#endif
  }
}

int idra_net_save(const idra_net *net, idra_persist_writer *w) {
  if (!net || !w) return IDRA_EINVAL;
  idra_persist_chunk_begin(w, IDRA_PERSIST_NET, 0);
  idra_persist_put_u32(w, net->n_modules);
  for (uint32_t i = 0; i < net->n_modules; i++) {
    const idra_im *im = &net->modules[i];
    idra_persist_put_u32(w, im->params.input_dim);
    idra_persist_put_u32(w, im->params.ica.max_components);
    idra_persist_put_u32(w, im->params.kmeans.max_clusters);
    idra_persist_put_u32(w, net->nodes[i].layer);
  }
  idra_persist_chunk_end(w);
  for (uint32_t i = 0; i < net->n_modules; i++) {
    const idra_im *im = &net->modules[i];
    idra_persist_chunk_begin(w, IDRA_PERSIST_IM, i);
    uint32_t kind = im->phase == IDRA_IM_TRAINED ? IDRA_PERSIST_IM_TRAINED : im_saves_samples(im) ? IDRA_PERSIST_IM_COLLECTING : IDRA_PERSIST_IM_UNTRAINED;
    idra_persist_put_u32(w, kind);
    if (kind == IDRA_PERSIST_IM_COLLECTING) {
      idra_persist_put_u32(w, im->collected);
      idra_persist_put_s(w, im->samples, (size_t)im->collected * im->params.input_dim);
    } else if (kind == IDRA_PERSIST_IM_TRAINED) {
      const idra_ica_model *m = &im->ica;
      size_t k = m->n_components, d = m->dim;
      idra_persist_put_u32(w, (uint32_t)k);
      idra_persist_put_s(w, m->mean, d);
      idra_persist_put_s(w, m->ic, k * d);
      for (size_t r = 0; r < k; r++) idra_persist_put_u32(w, (uint32_t)m->ic_shift[r]);
      idra_persist_put_acc(w, m->offset, k);
      idra_persist_put_u32(w, im->kmeans.count);
      for (uint32_t c = 0; c < im->kmeans.count; c++) idra_persist_put_u32(w, im->kmeans.counts[c]);
      put_sum(w, im->kmeans.sums, (size_t)im->kmeans.count * k);
      idra_persist_put_u32(w, im->ontogenetic.count);
      idra_persist_put_s(w, im->ontogenetic.weights, im->ontogenetic.count);
    }
    idra_persist_chunk_end(w);
  }
  return w->err;
}

static idra_kmeans_sum get_sum(idra_persist_chunk *c) {
  uint64_t u = idra_persist_get_u64(c);
#if IDRA_SCALAR_FIXED
  return u >= 0x8000000000000000u ? -(int64_t)(~u) - 1 : (int64_t)u;
#else
  double d;
  memcpy(&d, &u, 8);
  return d;
#endif
}

static int finite_s(idra_s v) {
#if IDRA_SCALAR_FIXED
  (void)v;
  return 1;
#else
  return v == v && v <= IDRA_S_MAX && v >= IDRA_S_MIN;
#endif
}

/* Reads (apply = 0: only checks) or installs (apply = 1) module im's chunk.
 * The check pass accepts exactly what the install pass can install. */
static int im_chunk(idra_im *im, idra_persist_chunk *c, int apply) {
  uint32_t kind = idra_persist_get_u32(c);
  if (c->err || kind > IDRA_PERSIST_IM_COLLECTING) return IDRA_ECORRUPT;
  if (kind != IDRA_PERSIST_IM_TRAINED) {
    const size_t d = im->params.input_dim;
    uint32_t n = 0;
    if (kind == IDRA_PERSIST_IM_COLLECTING) {
      n = idra_persist_get_u32(c);
      if (c->err || n == 0 || n > im->params.train_samples) return IDRA_ECORRUPT;
    }
    if (idra_persist_remaining(c) != 4 * (size_t)n * d) return IDRA_ECORRUPT;
    if (apply) {
      uint32_t kept = im->samples ? n : 0; /* run storage keeps no samples: it waits for a model */
      idra_persist_get_s(c, im->samples, (size_t)kept * d);
      im->collected = kept;
      im->phase = kept == im->params.train_samples ? IDRA_IM_READY : IDRA_IM_COLLECTING;
      im->ica.n_components = 0;
      im->ontogenetic.count = 0;
      memset(im->activations, 0, im->params.kmeans.max_clusters * sizeof(idra_s));
    } else {
      for (size_t j = 0; j < (size_t)n * d; j++) {
        idra_s v;
        idra_persist_get_s(c, &v, 1);
        if (!finite_s(v)) return IDRA_ECORRUPT;
      }
    }
    return IDRA_OK;
  }
  idra_ica_model *m = &im->ica;
  const size_t d = m->dim;
  uint32_t k = idra_persist_get_u32(c);
  if (c->err || k == 0 || k > m->capacity) return IDRA_ECORRUPT;
  if (idra_persist_remaining(c) < 4 * d + (size_t)k * (4 * d + 12)) return IDRA_ECORRUPT;
  /* In-place storage reads the rows where they are: the saved little-endian
   * words are the target's own (idra_im_storage_valid), if aligned. */
  const uint8_t *rows = c->data + c->pos + 4 * d;
  if (im->storage == IDRA_IM_STORAGE_IN_PLACE && ((uintptr_t)rows & 3u) != 0) return IDRA_EINVAL;
  if (apply) {
    m->n_components = k;
    idra_persist_get_s(c, m->mean, d);
    if (im->storage == IDRA_IM_STORAGE_IN_PLACE) {
      m->ic = (idra_s *)(uintptr_t)rows; /* never written: a module in this storage cannot train */
      idra_persist_get_s(c, NULL, (size_t)k * d);
    } else {
      idra_persist_get_s(c, m->ic, (size_t)k * d);
    }
  } else {
    for (size_t j = 0; j < d; j++) {
      idra_s v;
      idra_persist_get_s(c, &v, 1);
      if (!finite_s(v)) return IDRA_ECORRUPT;
    }
    for (size_t j = 0; j < (size_t)k * d; j++) {
      idra_s v;
      idra_persist_get_s(c, &v, 1);
#if IDRA_SCALAR_FIXED
      if (v >= (1 << 23) || v <= -(1 << 23)) return IDRA_ECORRUPT; /* keeps project's 64-bit sums exact */
#endif
      if (!finite_s(v)) return IDRA_ECORRUPT;
    }
  }
  for (uint32_t r = 0; r < k; r++) {
    int32_t sh = (int32_t)idra_persist_get_u32(c);
#if IDRA_SCALAR_FIXED
    if (sh < -16 || sh > 47) return IDRA_ECORRUPT; /* project shifts by 16 + ic_shift */
#else
    if (sh != 0) return IDRA_ECORRUPT;
#endif
    if (apply) m->ic_shift[r] = sh;
  }
  for (uint32_t r = 0; r < k; r++) {
    idra_acc off;
    idra_persist_get_acc(c, &off, 1);
#if !IDRA_SCALAR_FIXED
    if (!(off == off && off < 1e300 && off > -1e300)) return IDRA_ECORRUPT;
#endif
    if (apply) m->offset[r] = off;
  }
  if (c->err) return IDRA_ECORRUPT;
  if (apply) {
    int rc = idra_im_activate(im); /* builds the clusterer for k components, clears weights */
    if (rc != IDRA_OK) return rc;
  }
  uint32_t count = idra_persist_get_u32(c);
  if (c->err || count > im->params.kmeans.max_clusters) return IDRA_ECORRUPT;
  if (idra_persist_remaining(c) < (size_t)count * (4 + 8 * (size_t)k)) return IDRA_ECORRUPT;
  const size_t counts_at = c->pos;
  for (uint32_t i = 0; i < count; i++) {
    uint32_t n_i = idra_persist_get_u32(c);
    if (n_i == 0) return IDRA_ECORRUPT;
    if (apply) im->kmeans.counts[i] = n_i;
  }
  for (uint32_t i = 0; i < count; i++) {
    uint32_t n_i = (uint32_t)get_le(c->data + counts_at + 4 * (size_t)i, 4);
    for (uint32_t j = 0; j < k; j++) {
      idra_kmeans_sum sm = get_sum(c);
      /* the mean's range, as idra_kmeans_restore checks it */
#if IDRA_SCALAR_FIXED
      uint64_t u = sm >= 0 ? (uint64_t)sm : 0u - (uint64_t)sm;
      if (u / n_i > (uint64_t)IDRA_KMEANS_RANGE) return IDRA_ECORRUPT;
#else
      double mm = sm / (double)n_i;
      if (!(mm >= -(double)IDRA_KMEANS_RANGE && mm <= (double)IDRA_KMEANS_RANGE)) return IDRA_ECORRUPT;
#endif
      if (apply) im->kmeans.sums[(size_t)i * k + j] = sm;
    }
  }
  if (c->err) return IDRA_ECORRUPT;
  if (apply) {
    int rc = idra_kmeans_restore(&im->kmeans, count, im->kmeans.sums, im->kmeans.counts);
    if (rc != IDRA_OK) return rc;
  }
  uint32_t wn = idra_persist_get_u32(c);
  if (c->err || wn != count) return IDRA_ECORRUPT; /* one weight per category */
  for (uint32_t i = 0; i < wn; i++) {
    idra_s wv;
    idra_persist_get_s(c, &wv, 1);
    if (!(wv >= 0 && wv <= IDRA_ONE) || (wv >= im->ontogenetic.params.fix_threshold && wv != IDRA_ONE))
      return IDRA_ECORRUPT;
    if (apply) im->ontogenetic.weights[i] = wv;
  }
  if (c->err || idra_persist_remaining(c) != 0) return IDRA_ECORRUPT;
  if (apply) {
    im->ontogenetic.count = wn;
    im->collected = 0;
  }
  return IDRA_OK;
}

int idra_net_load(idra_net *net, const idra_persist_reader *r) {
  if (!net || !r || !r->buf) return IDRA_EINVAL;
  idra_persist_chunk c;
  if (idra_persist_find(r, IDRA_PERSIST_NET, 0, &c) != IDRA_OK) return IDRA_ECORRUPT;
  uint32_t n = idra_persist_get_u32(&c);
  if (c.err) return IDRA_ECORRUPT;
  if (n != net->n_modules) return IDRA_EMISMATCH;
  if (idra_persist_remaining(&c) != 16 * (size_t)n) return IDRA_ECORRUPT;
  for (uint32_t i = 0; i < n; i++) {
    const idra_im *im = &net->modules[i];
    uint32_t dim = idra_persist_get_u32(&c), comp = idra_persist_get_u32(&c), cats = idra_persist_get_u32(&c),
             layer = idra_persist_get_u32(&c);
    if (dim != im->params.input_dim || comp != im->params.ica.max_components ||
        cats != im->params.kmeans.max_clusters || layer != net->nodes[i].layer)
      return IDRA_EMISMATCH;
  }
  /* pass 1: check every module's chunk; pass 2: install */
  for (int apply = 0; apply < 2; apply++)
    for (uint32_t i = 0; i < n; i++) {
      if (idra_persist_find(r, IDRA_PERSIST_IM, i, &c) != IDRA_OK) return IDRA_ECORRUPT;
      int rc = im_chunk(&net->modules[i], &c, apply);
      if (rc != IDRA_OK) return rc; /* pass 2 cannot fail after pass 1 */
    }
  memset(net->prev_relevant, 0, sizeof net->prev_relevant);
  for (uint32_t i = 0; i < n; i++)
    if (net->prev_out[i]) memset(net->prev_out[i], 0, idra_im_output_len(&net->modules[i].params) * sizeof(idra_s));
  return IDRA_OK;
}

int idra_net_save_blob(const idra_net *net, void *buf, size_t cap, size_t *len) {
  idra_persist_writer w;
  int rc = idra_persist_writer_init(&w, buf, cap);
  if (rc != IDRA_OK) return rc;
  rc = idra_net_save(net, &w);
  int rc2 = idra_persist_writer_finish(&w, len);
  return rc != IDRA_OK ? rc : rc2;
}

int idra_net_load_blob(idra_net *net, const void *buf, size_t len) {
  idra_persist_reader r;
  int rc = idra_persist_reader_init(&r, buf, len);
  if (rc != IDRA_OK) return rc;
  return idra_net_load(net, &r);
}
