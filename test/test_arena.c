/* The arena: alignment, exhaustion, mark/reset and the sizing helpers. */
#include "test_util.h"

#include "idra/arena.h"

static void allocations_are_aligned_even_in_a_misaligned_buffer(void **state) {
  (void)state;
  static uint8_t buf[256 + 1];
  idra_arena a;
  assert_int_equal(idra_arena_init(&a, buf + 1, 256), IDRA_OK);
  size_t aligns[] = {1, 2, 4, 8, 16, 32, 64};
  for (size_t i = 0; i < sizeof aligns / sizeof aligns[0]; i++) {
    uint8_t *p = idra_arena_alloc(&a, 3, aligns[i]);
    assert_non_null(p);
    assert_int_equal((uintptr_t)p % aligns[i], 0);
    assert_true(p >= buf + 1 && p + 3 <= buf + 1 + 256);
  }
  void *d = idra_arena_alloc(&a, 1, 0); /* 0 = the default alignment */
  assert_non_null(d);
  assert_int_equal((uintptr_t)d % IDRA_ARENA_ALIGN, 0);
  assert_null(idra_arena_alloc(&a, 1, 3)); /* not a power of two */
}

static void a_full_arena_returns_null_and_stays_unchanged(void **state) {
  (void)state;
  _Alignas(32) uint8_t buf[64];
  idra_arena a;
  assert_int_equal(idra_arena_init(&a, buf, sizeof buf), IDRA_OK);
  assert_non_null(idra_arena_alloc(&a, 60, 1));
  size_t used = a.used;
  assert_null(idra_arena_alloc(&a, 5, 1));
  assert_int_equal(a.used, used);
  assert_non_null(idra_arena_alloc(&a, 4, 1)); /* exactly what is left */
  assert_int_equal(idra_arena_remaining(&a), 0);
  assert_null(idra_arena_alloc(&a, 1, 1));
  assert_non_null(idra_arena_alloc(&a, 0, 1));
  /* Padding alone can exhaust it: 31 bytes of padding, 16 left. */
  assert_int_equal(idra_arena_init(&a, buf, 17), IDRA_OK);
  assert_non_null(idra_arena_alloc(&a, 1, 1));
  assert_null(idra_arena_alloc(&a, 1, 32));
  /* Huge requests cannot wrap the arithmetic. */
  assert_null(idra_arena_alloc(&a, SIZE_MAX, 1));
}

static void mark_and_reset_release_scratch(void **state) {
  (void)state;
  _Alignas(16) uint8_t buf[128];
  idra_arena a;
  assert_int_equal(idra_arena_init(&a, buf, sizeof buf), IDRA_OK);
  assert_non_null(idra_arena_alloc(&a, 16, 16));
  idra_arena_mark_t m = idra_arena_mark(&a);
  uint8_t *p1 = idra_arena_alloc(&a, 100, 1);
  assert_non_null(p1);
  assert_null(idra_arena_alloc(&a, 100, 1));
  idra_arena_reset(&a, m);
  uint8_t *p2 = idra_arena_alloc(&a, 100, 1);
  assert_ptr_equal(p1, p2);
  idra_arena_reset(&a, a.used + 5); /* a mark past the fill level is ignored */
  assert_int_equal(a.used, 116);
}

static void zalloc_clears(void **state) {
  (void)state;
  uint8_t buf[32];
  memset(buf, 0xAB, sizeof buf);
  idra_arena a;
  assert_int_equal(idra_arena_init(&a, buf, sizeof buf), IDRA_OK);
  uint8_t *p = idra_arena_zalloc(&a, 8, 1);
  assert_non_null(p);
  for (int i = 0; i < 8; i++) assert_int_equal(p[i], 0);
  assert_int_equal(p[8], 0xAB); /* nothing past the request is touched */
}

static void bad_arguments_are_refused(void **state) {
  (void)state;
  idra_arena a;
  assert_int_equal(idra_arena_init(NULL, NULL, 0), IDRA_EINVAL);
  assert_int_equal(idra_arena_init(&a, NULL, 10), IDRA_EINVAL);
  assert_int_equal(idra_arena_init(&a, NULL, 0), IDRA_OK);
  assert_null(idra_arena_alloc(&a, 1, 1));
  assert_null(idra_arena_alloc(NULL, 1, 1));
}

static void sizing_helpers_bound_the_real_use_and_refuse_overflow(void **state) {
  (void)state;
  size_t total = 0;
  assert_int_equal(idra_arena_size_add(&total, 10, 8), IDRA_OK);
  assert_int_equal(idra_arena_size_add(&total, 3, 0), IDRA_OK);
  assert_int_equal(idra_arena_size_add(&total, 7, 1), IDRA_OK);
  /* However the buffer is aligned, the three allocations fit in total. */
  static uint8_t buf[64 + 16];
  for (size_t off = 0; off < 16; off++) {
    idra_arena a;
    assert_int_equal(idra_arena_init(&a, buf + off, total), IDRA_OK);
    assert_non_null(idra_arena_alloc(&a, 10, 8));
    assert_non_null(idra_arena_alloc(&a, 3, 0));
    assert_non_null(idra_arena_alloc(&a, 7, 1));
  }
  size_t before = total;
  assert_int_equal(idra_arena_size_add(&total, SIZE_MAX - 2, 8), IDRA_ERANGE);
  assert_int_equal(total, before);
  assert_int_equal(idra_arena_size_add(&total, 1, 6), IDRA_EINVAL);
  size_t prod;
  assert_int_equal(idra_size_mul(&prod, 1000, 1000), IDRA_OK);
  assert_int_equal(prod, 1000000);
  assert_int_equal(idra_size_mul(&prod, SIZE_MAX / 2, 3), IDRA_ERANGE);
  assert_int_equal(idra_size_mul(NULL, 1, 1), IDRA_EINVAL);
}

/* A split arena: the first buffer until a request does not fit, then the
 * second; a mark is one position over both, and a reset before the move
 * returns to the first buffer. */
static void a_split_arena_continues_in_its_second_buffer(void **state) {
  (void)state;
  _Alignas(16) uint8_t sram[64], ccm[96];
  idra_arena a;
  assert_int_equal(idra_arena_init_split(&a, sram, sizeof sram, ccm, sizeof ccm), IDRA_OK);
  assert_int_equal(idra_arena_remaining(&a), 160);
  uint8_t *p1 = idra_arena_alloc(&a, 40, 16);
  assert_ptr_equal(p1, sram);
  idra_arena_mark_t before_move = idra_arena_mark(&a);
  uint8_t *p2 = idra_arena_alloc(&a, 32, 16); /* 24 left in sram: moves to ccm */
  assert_ptr_equal(p2, ccm);
  assert_int_equal(a.used, 64 + 32);
  uint8_t *p3 = idra_arena_alloc(&a, 8, 16); /* stays in ccm: sram's rest is not reused */
  assert_ptr_equal(p3, ccm + 32);
  assert_int_equal(idra_arena_remaining(&a), 96 - 40);
  idra_arena_mark_t in_ccm = idra_arena_mark(&a);
  assert_null(idra_arena_alloc(&a, 57, 1)); /* a failure leaves it unchanged */
  assert_int_equal(idra_arena_mark(&a), in_ccm);
  assert_non_null(idra_arena_alloc(&a, 56, 1));
  assert_int_equal(idra_arena_remaining(&a), 0);
  idra_arena_reset(&a, in_ccm);
  assert_ptr_equal(idra_arena_alloc(&a, 8, 8), ccm + 40);
  idra_arena_reset(&a, before_move);
  assert_ptr_equal(idra_arena_alloc(&a, 24, 1), sram + 40); /* back in sram */
  assert_int_equal(idra_arena_remaining(&a), 96);
  /* a request larger than either buffer fails, whatever the sum */
  idra_arena_reset(&a, 0);
  assert_null(idra_arena_alloc(&a, 100, 1));
  assert_int_equal(a.used, 0);
  /* bad arguments */
  assert_int_equal(idra_arena_init_split(&a, sram, 8, NULL, 8), IDRA_EINVAL);
  assert_int_equal(idra_arena_init_split(&a, sram, SIZE_MAX, ccm, 2), IDRA_EINVAL);
  assert_int_equal(idra_arena_init_split(NULL, sram, 8, ccm, 8), IDRA_EINVAL);
  /* no second buffer: a plain arena */
  assert_int_equal(idra_arena_init_split(&a, sram, sizeof sram, NULL, 0), IDRA_OK);
  assert_non_null(idra_arena_alloc(&a, 64, 1));
  assert_null(idra_arena_alloc(&a, 1, 1));
  assert_non_null(idra_arena_alloc(&a, 0, 1));
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(allocations_are_aligned_even_in_a_misaligned_buffer),
    cmocka_unit_test(a_full_arena_returns_null_and_stays_unchanged),
    cmocka_unit_test(mark_and_reset_release_scratch),
    cmocka_unit_test(zalloc_clears),
    cmocka_unit_test(bad_arguments_are_refused),
    cmocka_unit_test(sizing_helpers_bound_the_real_use_and_refuse_overflow),
    cmocka_unit_test(a_split_arena_continues_in_its_second_buffer),
  };
  return cmocka_run_group_tests_name("arena_" IDRA_SCALAR_NAME, tests, NULL, NULL);
}
