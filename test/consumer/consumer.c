/* A consumer of the installed library, built with nothing but
 * `pkg-config --cflags --libs idra` (or idra-float): proves the installed
 * headers, generated config.h and .pc files fit together. */
#include <stdio.h>

#include <idra/scalar.h>
#include <idra/vec.h>

int main(void) {
  idra_s v[3] = {IDRA_C(3.0), IDRA_C(4.0), 0};
  double norm = idra_to_double(idra_vec_norm(v, 3));
  printf("consumer (%s build): |(3,4,0)| = %.4f\n", IDRA_SCALAR_NAME, norm);
  return norm > 4.999 && norm < 5.001 ? 0 : 1;
}
