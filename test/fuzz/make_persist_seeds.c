/* Writes the saved-state fuzzer's seed corpus: real blobs of the fuzz
 * network (untrained, layer 1 trained, both layers trained with categories,
 * the last also with an origin chunk).
 * Usage: make_persist_seeds DIR */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "idra/persist.h"
#include "idra/rng.h"
#include "persist_fuzz_net.h"

static _Alignas(16) uint8_t arena_buf[8 << 20], ws_buf[8 << 20], blob[1 << 20];

/* Writes net's blob, with an origin chunk first when origin is not NULL. */
static int write_blob(const char *dir, const char *name, const idra_net *net, const idra_persist_origin *origin) {
  size_t len;
  idra_persist_writer w;
  if (idra_persist_writer_init(&w, blob, sizeof blob) != IDRA_OK) return 1;
  if (origin) idra_persist_put_origin(&w, origin);
  if (idra_net_save(net, &w) != IDRA_OK || idra_persist_writer_finish(&w, &len) != IDRA_OK) return 1;
  char path[4096];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  FILE *f = fopen(path, "wb");
  if (!f || fwrite(blob, 1, len, f) != len || fclose(f) != 0) return 1;
  return 0;
}

int main(int argc, char **argv) {
  if (argc != 2) {
    fprintf(stderr, "usage: make_persist_seeds DIR\n");
    return 2;
  }
  mkdir(argv[1], 0777);
  idra_net_module_desc m[2];
  idra_net_desc d;
  fz_desc(m, &d);
  idra_net net;
  idra_arena a, ws;
  if (idra_arena_init(&a, arena_buf, sizeof arena_buf) || idra_arena_init(&ws, ws_buf, sizeof ws_buf) ||
      idra_net_init(&net, &d, IDRA_IM_STORAGE_TRAINING, &a, NULL))
    return 1;
  int bad = write_blob(argv[1], "untrained", &net, NULL);
  idra_rng r;
  idra_rng_seed(&r, 1, 1);
  static idra_s protos[4][FZ_DIM], x[FZ_DIM];
  for (int p = 0; p < 4; p++)
    for (int j = 0; j < FZ_DIM; j++) protos[p][j] = idra_rng_uniform01(&r);
  idra_filter_view v[IDRA_FILTER_KIND_COUNT] = {{0}};
  v[IDRA_FILTER_LOGPOLAR_GRAY] = (idra_filter_view){x, FZ_DIM};
  for (int t = 0; t < 3000 && !idra_net_trained(&net); t++) {
    int p = (int)idra_rng_below(&r, 4);
    for (int j = 0; j < FZ_DIM; j++)
      x[j] = idra_add(protos[p][j], idra_mul(idra_from_double(0.05), idra_rng_gauss(&r)));
    if (idra_net_step(&net, v, idra_from_double(t % 3 ? 0.1 : 0.9)) != IDRA_OK) return 1;
    uint32_t trained = 0;
    if (idra_net_train(&net, &ws, &trained) != IDRA_OK) return 1;
    if (trained && net.modules[1].phase != IDRA_IM_TRAINED) bad |= write_blob(argv[1], "layer1", &net, NULL);
  }
  bad |= write_blob(argv[1], "trained", &net, NULL);
  const idra_persist_origin origin = {0x0123456789abcdefull, "fuzz seed"};
  bad |= write_blob(argv[1], "trained_origin", &net, &origin);
  return bad;
}
