/* Saved state: CRC-32, the chunk writer and reader, network save -> load ->
 * identical behaviour, refusal of every single-bit flip and truncation of a
 * small blob and of 10,000 seeded flips of an experiment-1-sized blob, shape
 * and scalar-kind mismatches, all-or-nothing loading; the origin record and
 * idra_persist_peek's account of good and damaged blobs. */
#include "im_fixture.h"

#include <stdlib.h>

#include "idra/crc32.h"
#include "idra/persist.h"

enum { DIM = 12, COMPS = 3, CATS = 5, SAMPLES = 80 };

static _Alignas(16) uint8_t arena_a[2 << 20], arena_b[2 << 20], ws_buf[32 << 20];

static void crc32_matches_the_standard(void **state) {
  (void)state;
  assert_int_equal(idra_crc32(0, "123456789", 9), 0xCBF43926u);
  assert_int_equal(idra_crc32(0, "", 0), 0);
  /* continued in pieces = in one go */
  assert_int_equal(idra_crc32(idra_crc32(0, "1234", 4), "56789", 5), 0xCBF43926u);
}

/* A one-module network of the given shape in the given arena buffer. */
static void make_net(idra_net *net, uint8_t *buf, size_t size, idra_im_params p, idra_im_storage st) {
  idra_net_module_desc m = fx_filter_module("IM.1", 1, IDRA_FILTER_LOGPOLAR_GRAY, p);
  idra_net_desc d = {1, &m, {0}, IDRA_NET_NONE};
  d.filter_len[IDRA_FILTER_LOGPOLAR_GRAY] = p.input_dim;
  idra_arena a;
  assert_int_equal(idra_arena_init(&a, buf, size), IDRA_OK);
  assert_int_equal(idra_net_init(net, &d, st, &a, NULL), IDRA_OK);
}

static idra_s input[FX_MAX_DIM];

static void step(idra_net *net, fx_source *s, idra_s phylo) {
  fx_sample(s, -1, input);
  idra_filter_view v[IDRA_FILTER_KIND_COUNT] = {{0}};
  v[IDRA_FILTER_LOGPOLAR_GRAY] = (idra_filter_view){input, s->dim};
  assert_int_equal(idra_net_step(net, v, phylo), IDRA_OK);
}

/* Trains net on s and lets it categorise and learn for `steps` steps. */
static void train_and_learn(idra_net *net, fx_source *s, int steps) {
  idra_arena ws;
  assert_int_equal(idra_arena_init(&ws, ws_buf, sizeof ws_buf), IDRA_OK);
  while (net->modules[0].phase == IDRA_IM_COLLECTING) step(net, s, 0);
  uint32_t trained;
  assert_int_equal(idra_net_train(net, &ws, &trained), IDRA_OK);
  for (int t = 0; t < steps; t++) step(net, s, (t % 4 == 0) ? S(0.9) : S(0.2));
}

/* The tests' small network (training storage, in arena_a), trained on the
 * fixture source of this seed and run for `steps` steps. */
static void trained_net(idra_net *net, uint64_t seed, int steps) {
  make_net(net, arena_a, sizeof arena_a, fx_params(DIM, COMPS, CATS, SAMPLES), IDRA_IM_STORAGE_TRAINING);
  fx_source s;
  fx_source_init(&s, DIM, seed);
  train_and_learn(net, &s, steps);
}

static uint8_t blob[256 << 10], blob2[256 << 10], copy[256 << 10];

static void writer_and_reader(void **state) {
  (void)state;
  idra_persist_writer w;
  assert_int_equal(idra_persist_writer_init(&w, blob, sizeof blob), IDRA_OK);
  idra_persist_put_u32(&w, 1); /* outside a chunk */
  size_t len;
  assert_int_equal(idra_persist_writer_finish(&w, &len), IDRA_ESTATE);
  assert_int_equal(idra_persist_writer_init(&w, blob, sizeof blob), IDRA_OK);
  idra_persist_chunk_begin(&w, IDRA_PERSIST_FOURCC('T', 'E', 'S', 'T'), 7);
  idra_persist_put_u32(&w, 0xdeadbeefu);
  idra_persist_put_u64(&w, 0x0123456789abcdefull);
  idra_s sv[2] = {S(-1.5), S(0.25)};
  idra_acc av[1] = {idra_acc_from(S(-3.0))};
  idra_persist_put_s(&w, sv, 2);
  idra_persist_put_acc(&w, av, 1);
  idra_persist_put_bytes(&w, "abc", 3);
  assert_int_equal(idra_persist_writer_finish(&w, &len), IDRA_ESTATE); /* chunk still open */
  idra_persist_chunk_end(&w);
  assert_int_equal(idra_persist_writer_finish(&w, &len), IDRA_ESTATE); /* the error sticks */
  /* again, properly */
  assert_int_equal(idra_persist_writer_init(&w, blob, sizeof blob), IDRA_OK);
  idra_persist_chunk_begin(&w, IDRA_PERSIST_FOURCC('T', 'E', 'S', 'T'), 7);
  idra_persist_put_u32(&w, 0xdeadbeefu);
  idra_persist_put_u64(&w, 0x0123456789abcdefull);
  idra_persist_put_s(&w, sv, 2);
  idra_persist_put_acc(&w, av, 1);
  idra_persist_put_bytes(&w, "abc", 3);
  idra_persist_chunk_end(&w);
  assert_int_equal(idra_persist_writer_finish(&w, &len), IDRA_OK);
  assert_int_equal(len, IDRA_PERSIST_HEADER_BYTES + IDRA_PERSIST_CHUNK_HEADER_BYTES + 4 + 8 + 8 + 8 + 4);
  assert_memory_equal(blob, "IDRS", 4);
  idra_persist_reader r;
  assert_int_equal(idra_persist_reader_init(&r, blob, len), IDRA_OK);
  assert_int_equal(r.chunks, 1);
  idra_persist_chunk c;
  assert_int_equal(idra_persist_find(&r, IDRA_PERSIST_FOURCC('T', 'E', 'S', 'T'), 7, &c), IDRA_OK);
  assert_int_equal(idra_persist_get_u32(&c), 0xdeadbeefu);
  assert_true(idra_persist_get_u64(&c) == 0x0123456789abcdefull);
  idra_s sg[2];
  idra_acc ag[1];
  idra_persist_get_s(&c, sg, 2);
  idra_persist_get_acc(&c, ag, 1);
  assert_memory_equal(sg, sv, sizeof sv);
  assert_true(ag[0] == av[0]);
  assert_int_equal(idra_persist_remaining(&c), 3);
  assert_int_equal(idra_persist_get_u32(&c), 0); /* past the end: zero and an error */
  assert_int_equal(c.err, IDRA_ECORRUPT);
  assert_int_equal(idra_persist_find(&r, IDRA_PERSIST_FOURCC('T', 'E', 'S', 'T'), 8, &c), IDRA_ECORRUPT);
  assert_int_equal(idra_persist_chunk_at(&r, 0, &c), IDRA_OK);
  assert_int_equal(c.index, 7);
  assert_int_equal(idra_persist_chunk_at(&r, 1, &c), IDRA_ECORRUPT);
  /* a short buffer */
  assert_int_equal(idra_persist_writer_init(&w, blob, 30), IDRA_OK);
  idra_persist_chunk_begin(&w, 1, 0);
  idra_persist_put_u64(&w, 1);
  idra_persist_chunk_end(&w);
  assert_int_equal(idra_persist_writer_finish(&w, &len), IDRA_ENOMEM);
  assert_int_equal(idra_persist_reader_init(&r, blob, 3), IDRA_ECORRUPT);
  assert_int_equal(idra_persist_reader_init(NULL, blob, 3), IDRA_EINVAL);
}

/* Both nets run the same inputs for n steps: outputs bit-identical. */
static void same_behaviour(idra_net *a, idra_net *b, uint64_t seed, uint32_t dim, int n) {
  fx_source sa, sb;
  fx_source_init(&sa, dim, seed);
  fx_source_init(&sb, dim, seed);
  for (int t = 0; t < n; t++) {
    idra_s phylo = (t % 5 == 0) ? S(0.85) : S(0.1);
    step(a, &sa, phylo);
    step(b, &sb, phylo);
    const idra_im *ia = &a->modules[0], *ib = &b->modules[0];
    assert_true(ia->relevant == ib->relevant && ia->ontogenetic_signal == ib->ontogenetic_signal);
    assert_memory_equal(ia->activations, ib->activations, idra_im_output_len(&ia->params) * sizeof(idra_s));
    assert_int_equal(ia->kmeans.count, ib->kmeans.count);
  }
}

static void save_load_then_identical_behaviour(void **state) {
  (void)state;
  idra_im_params p = fx_params(DIM, COMPS, CATS, SAMPLES);
  idra_net a, b;
  trained_net(&a, 5, 300);
  make_net(&b, arena_b, sizeof arena_b, p, IDRA_IM_STORAGE_RUN); /* run storage: model only */
  assert_true(a.modules[0].kmeans.count >= 2);
  size_t len;
  assert_int_equal(idra_net_save_blob(&a, blob, sizeof blob, &len), IDRA_OK);
  assert_int_equal(len, idra_net_blob_bytes(&a));
  assert_true(len <= 4096);
  assert_int_equal(idra_net_save_blob(&a, blob, len - 1, &len), IDRA_ENOMEM);
  assert_int_equal(idra_net_save_blob(&a, blob, sizeof blob, &len), IDRA_OK);
  assert_int_equal(idra_net_load_blob(&b, blob, len), IDRA_OK);
  /* the loaded net saves the same blob */
  size_t len2;
  assert_int_equal(idra_net_save_blob(&b, blob2, sizeof blob2, &len2), IDRA_OK);
  assert_int_equal(len2, len);
  assert_memory_equal(blob, blob2, len);
  same_behaviour(&a, &b, 77, DIM, 1000);
  /* an untrained net saves and loads too (it stays untrained) */
  idra_net u;
  make_net(&u, arena_b, sizeof arena_b, p, IDRA_IM_STORAGE_RUN);
  assert_int_equal(idra_net_save_blob(&u, blob2, sizeof blob2, &len2), IDRA_OK);
  make_net(&b, arena_b, sizeof arena_b, p, IDRA_IM_STORAGE_RUN);
  assert_int_equal(idra_net_load_blob(&b, blob, len), IDRA_OK);
  assert_int_equal(idra_net_load_blob(&b, blob2, len2), IDRA_OK);
  assert_int_equal(b.modules[0].phase, IDRA_IM_COLLECTING);
}

/* Saves net into buf (the reference of "unchanged"). */
static size_t snapshot(const idra_net *net, uint8_t *buf) {
  size_t len;
  assert_int_equal(idra_net_save_blob(net, buf, sizeof blob2, &len), IDRA_OK);
  return len;
}

static void every_flip_and_truncation_is_refused(void **state) {
  (void)state;
  idra_im_params p = fx_params(DIM, COMPS, CATS, SAMPLES);
  idra_net a, b;
  make_net(&a, arena_a, sizeof arena_a, p, IDRA_IM_STORAGE_TRAINING);
  make_net(&b, arena_b, sizeof arena_b, p, IDRA_IM_STORAGE_TRAINING);
  fx_source s, s2;
  fx_source_init(&s, DIM, 8);
  fx_source_init(&s2, DIM, 9);
  train_and_learn(&a, &s, 200);
  train_and_learn(&b, &s2, 150); /* the target holds other learned state */
  size_t len = snapshot(&a, blob), blen = snapshot(&b, copy);
  assert_true(len <= 4096);
  static uint8_t now[8192];
  for (size_t bit = 0; bit < 8 * len; bit++) {
    blob[bit / 8] ^= (uint8_t)(1u << (bit % 8));
    int rc = idra_net_load_blob(&b, blob, len);
    if (rc != IDRA_ECORRUPT && rc != IDRA_EMISMATCH) fail_msg("bit %zu: load returned %d", bit, rc);
    blob[bit / 8] ^= (uint8_t)(1u << (bit % 8));
    if (bit % 97 == 0) { /* b untouched (checked on a sample of the flips: a save per flip is slow under ASan) */
      assert_int_equal(snapshot(&b, now), blen);
      assert_memory_equal(now, copy, blen);
    }
  }
  for (size_t n = 0; n < len; n++) assert_int_equal(idra_net_load_blob(&b, blob, n), IDRA_ECORRUPT);
  assert_int_equal(snapshot(&b, now), blen);
  assert_memory_equal(now, copy, blen);
  assert_int_equal(idra_net_load_blob(&b, blob, len), IDRA_OK);
}

/* Rewrites the CRC of a blob after an edit. */
static void reseal(uint8_t *b, size_t len) {
  uint32_t crc = idra_crc32(idra_crc32(0, b, 16), b + 20, len - 20);
  for (int i = 0; i < 4; i++) b[16 + i] = (uint8_t)(crc >> (8 * i));
}

static void mismatches_are_named(void **state) {
  (void)state;
  idra_im_params p = fx_params(DIM, COMPS, CATS, SAMPLES);
  idra_net a, b;
  trained_net(&a, 10, 100);
  size_t len = snapshot(&a, blob);
  /* another shape: more categories */
  idra_im_params q = p;
  q.kmeans.max_clusters = CATS + 1;
  make_net(&b, arena_b, sizeof arena_b, q, IDRA_IM_STORAGE_RUN);
  assert_int_equal(idra_net_load_blob(&b, blob, len), IDRA_EMISMATCH);
  q = p, q.input_dim = DIM + 1;
  make_net(&b, arena_b, sizeof arena_b, q, IDRA_IM_STORAGE_RUN);
  assert_int_equal(idra_net_load_blob(&b, blob, len), IDRA_EMISMATCH);
  /* the other scalar kind, another format version (resealed: only the field differs) */
  make_net(&b, arena_b, sizeof arena_b, p, IDRA_IM_STORAGE_RUN);
  memcpy(copy, blob, len);
  copy[6] ^= 1;
  reseal(copy, len);
  assert_int_equal(idra_net_load_blob(&b, copy, len), IDRA_EMISMATCH);
  memcpy(copy, blob, len);
  copy[4] = 2;
  reseal(copy, len);
  assert_int_equal(idra_net_load_blob(&b, copy, len), IDRA_EMISMATCH);
  /* resealed corruptions of values are still caught by the checks */
  memcpy(copy, blob, len);
  copy[0] = 'X';
  reseal(copy, len);
  assert_int_equal(idra_net_load_blob(&b, copy, len), IDRA_ECORRUPT);
  /* extra chunks of other modules (e.g. the Motor System's) are skipped */
  idra_persist_writer w;
  assert_int_equal(idra_persist_writer_init(&w, copy, sizeof copy), IDRA_OK);
  idra_persist_chunk_begin(&w, IDRA_PERSIST_FOURCC('M', 'O', 'T', '1'), 0);
  idra_persist_put_u32(&w, 42);
  idra_persist_chunk_end(&w);
  assert_int_equal(idra_net_save(&a, &w), IDRA_OK);
  size_t l2;
  assert_int_equal(idra_persist_writer_finish(&w, &l2), IDRA_OK);
  assert_int_equal(l2, len + IDRA_PERSIST_CHUNK_HEADER_BYTES + 4);
  assert_int_equal(idra_net_load_blob(&b, copy, l2), IDRA_OK);
  /* a blob without the network's chunks */
  assert_int_equal(idra_persist_writer_init(&w, copy, sizeof copy), IDRA_OK);
  assert_int_equal(idra_persist_writer_finish(&w, &l2), IDRA_OK);
  assert_int_equal(idra_net_load_blob(&b, copy, l2), IDRA_ECORRUPT);
  assert_int_equal(idra_net_load_blob(NULL, blob, len), IDRA_EINVAL);
}

/* A blob of net a with this origin (put first, as idra_agent_save does). */
static size_t snapshot_with_origin(const idra_net *net, const idra_persist_origin *o, uint8_t *buf) {
  idra_persist_writer w;
  size_t len;
  assert_int_equal(idra_persist_writer_init(&w, buf, sizeof blob2), IDRA_OK);
  idra_persist_put_origin(&w, o);
  assert_int_equal(idra_net_save(net, &w), IDRA_OK);
  assert_int_equal(idra_persist_writer_finish(&w, &len), IDRA_OK);
  assert_int_equal(len, idra_net_blob_bytes(net) + IDRA_PERSIST_ORIGIN_BYTES);
  return len;
}

/* Peeks buf[0..n): the result, and the fault it names. */
static void peek_is(const uint8_t *buf, size_t n, int rc, idra_persist_fault fault, idra_persist_info *info) {
  assert_int_equal(idra_persist_peek(buf, n, info), rc);
  assert_int_equal(info->fault, fault);
  idra_persist_reader r; /* the reader refuses what peek refuses, with the same code */
  assert_int_equal(idra_persist_reader_init(&r, buf, n), rc);
}

static void origin_round_trips_through_peek(void **state) {
  (void)state;
  idra_im_params p = fx_params(DIM, COMPS, CATS, SAMPLES);
  idra_net a, b;
  trained_net(&a, 10, 60);
  const idra_persist_origin o = {0x0123456789abcdefull, "tool 1.2"};
  size_t len = snapshot_with_origin(&a, &o, blob);
  size_t ln = snapshot(&a, blob2); /* the same state without an origin */
  idra_persist_info info;
  peek_is(blob, len, IDRA_OK, IDRA_PERSIST_FAULT_NONE, &info);
  assert_true(info.has_header && info.has_origin);
  assert_int_equal(info.version, IDRA_PERSIST_VERSION);
  assert_int_equal(info.scalar_kind, IDRA_PERSIST_SCALAR_KIND);
  assert_int_equal(info.scalar_kind, IDRA_SCALAR_FIXED ? IDRA_PERSIST_SCALAR_FIXED : IDRA_PERSIST_SCALAR_FLOAT);
  assert_int_equal(info.len, len);
  assert_int_equal(info.chunks, 1 + 1 + 1); /* origin, shape, one module */
  assert_int_equal(info.lib_version, IDRA_VERSION);
  assert_true(info.origin.config_hash == o.config_hash);
  assert_memory_equal(info.origin.tag, o.tag, IDRA_PERSIST_TAG_BYTES);
  /* the network loads from it (the origin chunk is skipped) and behaves the same */
  make_net(&b, arena_b, sizeof arena_b, p, IDRA_IM_STORAGE_RUN);
  assert_int_equal(idra_net_load_blob(&b, blob, len), IDRA_OK);
  same_behaviour(&a, &b, 5, DIM, 20);
  /* trailing bytes after the blob are not its own: peek reports its length */
  peek_is(blob, len + 8, IDRA_OK, IDRA_PERSIST_FAULT_NONE, &info);
  assert_int_equal(info.len, len);
  /* a tag of all 16 bytes, no NUL, round-trips */
  idra_persist_origin full = {~0ull, {0}};
  memcpy(full.tag, "0123456789abcdef", IDRA_PERSIST_TAG_BYTES);
  size_t lf = snapshot_with_origin(&a, &full, copy);
  peek_is(copy, lf, IDRA_OK, IDRA_PERSIST_FAULT_NONE, &info);
  assert_true(info.origin.config_hash == ~0ull);
  assert_memory_equal(info.origin.tag, full.tag, IDRA_PERSIST_TAG_BYTES);
  /* a network blob has no origin: still a good blob */
  peek_is(blob2, ln, IDRA_OK, IDRA_PERSIST_FAULT_NONE, &info);
  assert_true(info.has_header && !info.has_origin);
  /* only the origin's bytes (and the header's length, count and CRC) differ
   * from the plain network blob: the network's chunks are the same bytes */
  assert_int_equal(len - ln, IDRA_PERSIST_ORIGIN_BYTES);
  assert_memory_equal(blob + IDRA_PERSIST_HEADER_BYTES + IDRA_PERSIST_ORIGIN_BYTES, blob2 + IDRA_PERSIST_HEADER_BYTES,
                      ln - IDRA_PERSIST_HEADER_BYTES);
  /* writer misuse: NULL origin, origin inside an open chunk */
  idra_persist_writer w;
  assert_int_equal(idra_persist_writer_init(&w, copy, sizeof copy), IDRA_OK);
  idra_persist_put_origin(&w, NULL);
  assert_int_equal(idra_persist_writer_finish(&w, &ln), IDRA_EINVAL);
  assert_int_equal(idra_persist_writer_init(&w, copy, sizeof copy), IDRA_OK);
  idra_persist_chunk_begin(&w, 1, 0);
  idra_persist_put_origin(&w, &o);
  idra_persist_chunk_end(&w);
  assert_int_equal(idra_persist_writer_finish(&w, &ln), IDRA_ESTATE);
  assert_int_equal(idra_persist_peek(NULL, len, &info), IDRA_EINVAL);
  assert_int_equal(idra_persist_peek(blob, len, NULL), IDRA_EINVAL);
}

/* Peek on damaged blobs: each fault named, the info filled as far as the
 * blob could be read. */
static void peek_names_each_fault(void **state) {
  (void)state;
  idra_net a;
  trained_net(&a, 11, 30);
  const idra_persist_origin o = {0xfeedfacecafebeefull, "peek"};
  size_t len = snapshot_with_origin(&a, &o, blob);
  idra_persist_info info;
  /* every truncation: bad magic below 4 bytes, truncated after */
  for (size_t n = 0; n < len; n++) {
    peek_is(blob, n, IDRA_ECORRUPT, n < 4 ? IDRA_PERSIST_FAULT_MAGIC : IDRA_PERSIST_FAULT_TRUNCATED, &info);
    assert_int_equal(info.has_header, n >= IDRA_PERSIST_HEADER_BYTES);
    assert_false(info.has_origin);
    if (info.has_header) assert_int_equal(info.len, len);
  }
  /* another magic */
  memcpy(copy, blob, len);
  copy[1] = 'X';
  peek_is(copy, len, IDRA_ECORRUPT, IDRA_PERSIST_FAULT_MAGIC, &info);
  assert_false(info.has_header);
  /* a flipped bit in the origin's hash: the CRC catches it, the header was read */
  memcpy(copy, blob, len);
  copy[IDRA_PERSIST_HEADER_BYTES + IDRA_PERSIST_CHUNK_HEADER_BYTES] ^= 0x10;
  peek_is(copy, len, IDRA_ECORRUPT, IDRA_PERSIST_FAULT_CRC, &info);
  assert_true(info.has_header && !info.has_origin);
  /* a malformed header: reserved byte, length not a multiple of 4 (resealed) */
  memcpy(copy, blob, len);
  copy[7] = 1;
  reseal(copy, len);
  peek_is(copy, len, IDRA_ECORRUPT, IDRA_PERSIST_FAULT_HEADER, &info);
  memcpy(copy, blob, len);
  copy[8] ^= 1;
  peek_is(copy, len, IDRA_ECORRUPT, IDRA_PERSIST_FAULT_HEADER, &info);
  /* another format version: refused before the chunks, whose layout it may change */
  memcpy(copy, blob, len);
  copy[4] = (uint8_t)(IDRA_PERSIST_VERSION + 1);
  reseal(copy, len);
  peek_is(copy, len, IDRA_EMISMATCH, IDRA_PERSIST_FAULT_VERSION, &info);
  assert_int_equal(info.version, IDRA_PERSIST_VERSION + 1);
  assert_false(info.has_origin);
  /* the other scalar build's blob: refused, and still says where it is from */
  memcpy(copy, blob, len);
  copy[6] ^= 1;
  reseal(copy, len);
  peek_is(copy, len, IDRA_EMISMATCH, IDRA_PERSIST_FAULT_SCALAR, &info);
  assert_int_equal(info.scalar_kind, IDRA_PERSIST_SCALAR_KIND ^ 1u);
  assert_true(info.has_origin && info.origin.config_hash == o.config_hash);
  /* one chunk more than there are */
  memcpy(copy, blob, len);
  copy[12]++;
  reseal(copy, len);
  peek_is(copy, len, IDRA_ECORRUPT, IDRA_PERSIST_FAULT_CHUNKS, &info);
  /* an origin chunk of the wrong length */
  idra_persist_writer w;
  assert_int_equal(idra_persist_writer_init(&w, copy, sizeof copy), IDRA_OK);
  idra_persist_chunk_begin(&w, IDRA_PERSIST_ORIGIN, 0);
  idra_persist_put_u64(&w, o.config_hash);
  idra_persist_chunk_end(&w);
  size_t l2;
  assert_int_equal(idra_persist_writer_finish(&w, &l2), IDRA_OK);
  peek_is(copy, l2, IDRA_ECORRUPT, IDRA_PERSIST_FAULT_ORIGIN, &info);
  /* each fault has its own name */
  const idra_persist_fault faults[] = {
      IDRA_PERSIST_FAULT_NONE,    IDRA_PERSIST_FAULT_MAGIC,  IDRA_PERSIST_FAULT_TRUNCATED,
      IDRA_PERSIST_FAULT_HEADER,  IDRA_PERSIST_FAULT_CRC,    IDRA_PERSIST_FAULT_VERSION,
      IDRA_PERSIST_FAULT_CHUNKS,  IDRA_PERSIST_FAULT_ORIGIN, IDRA_PERSIST_FAULT_SCALAR,
  };
  for (size_t i = 0; i < sizeof faults / sizeof faults[0]; i++)
    for (size_t j = 0; j < i; j++)
      assert_string_not_equal(idra_persist_fault_name(faults[i]), idra_persist_fault_name(faults[j]));
  assert_non_null(strstr(idra_persist_fault_name(IDRA_PERSIST_FAULT_CRC), "CRC-32"));
  assert_string_equal(idra_persist_fault_name((idra_persist_fault)99), "unknown fault");
}

static void experiment1_blob_refuses_seeded_flips(void **state) {
  (void)state;
  /* The experiment-1 shape: 1,024 inputs, 32 components, 128 categories
   * (trained on 400 synthetic samples to keep the test short). */
  idra_im_params p = idra_im_default_params(1024);
  p.train_samples = 400;
  p.ica.max_iter = 50;
  p.ica.tol = IDRA_ICA_FRAC(1e-3);
  idra_net *a = malloc(sizeof *a), *b = malloc(sizeof *b);
  uint8_t *ab = malloc(16 << 20), *bb = malloc(1 << 20);
  assert_true(a && b && ab && bb);
  make_net(a, ab, 16 << 20, p, IDRA_IM_STORAGE_TRAINING);
  make_net(b, bb, 1 << 20, p, IDRA_IM_STORAGE_RUN);
  size_t run_bytes;
  idra_net_module_desc m = fx_filter_module("IM.1", 1, IDRA_FILTER_LOGPOLAR_GRAY, p);
  idra_net_desc d = {1, &m, {0}, IDRA_NET_NONE};
  d.filter_len[IDRA_FILTER_LOGPOLAR_GRAY] = 1024;
  assert_int_equal(idra_net_bytes(&d, IDRA_IM_STORAGE_RUN, &run_bytes), IDRA_OK);
  assert_true(run_bytes <= 256 * 1024);
  fx_source *s = malloc(sizeof *s);
  assert_non_null(s);
  fx_source_init(s, 1024, 12);
  train_and_learn(a, s, 200);
  size_t len = snapshot(a, blob);
  assert_true(len > 100000);
  int flips = 10000;
  const char *env = getenv("IDRA_PERSIST_FLIPS");
  if (env && atoi(env) > 0) flips = atoi(env);
  idra_rng r;
  idra_rng_seed(&r, 2024, 1);
  for (int i = 0; i < flips; i++) {
    size_t bit = ((size_t)idra_rng_u32(&r) << 32 | idra_rng_u32(&r)) % (8 * len);
    blob[bit / 8] ^= (uint8_t)(1u << (bit % 8));
    int rc = idra_net_load_blob(b, blob, len);
    if (rc != IDRA_ECORRUPT && rc != IDRA_EMISMATCH) fail_msg("flip %d (bit %zu): load returned %d", i, bit, rc);
    blob[bit / 8] ^= (uint8_t)(1u << (bit % 8));
  }
  assert_int_equal(b->modules[0].phase, IDRA_IM_COLLECTING); /* nothing was half-loaded */
  assert_int_equal(idra_net_load_blob(b, blob, len), IDRA_OK);
  same_behaviour(a, b, 13, 1024, 50);
  print_message("  experiment-1 blob: %zu bytes, run-mode arena %zu bytes, %d flips refused\n", len, run_bytes, flips);
  free(s);
  free(a), free(b), free(ab), free(bb);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(crc32_matches_the_standard),
    cmocka_unit_test(writer_and_reader),
    cmocka_unit_test(save_load_then_identical_behaviour),
    cmocka_unit_test(every_flip_and_truncation_is_refused),
    cmocka_unit_test(mismatches_are_named),
    cmocka_unit_test(origin_round_trips_through_peek),
    cmocka_unit_test(peek_names_each_fault),
    cmocka_unit_test(experiment1_blob_refuses_seeded_flips),
  };
  return cmocka_run_group_tests_name("persist_" IDRA_SCALAR_NAME, tests, NULL, NULL);
}
