/* main.c: the firmware example. Evaluates the generated C on fixed inputs and prints every
 * output, one "name index value" line each, with %.17g in double and %.9g in float (-DREAL_FLOAT
 * with the float packages), so that every value reads back exactly. The same file runs bare-metal
 * on QEMU's mps2-an386 (startup.S, mps2-an386.ld, semihosting) and on the host, and
 * tests/firmware_qemu_test compares the two.
 *
 * The packages are used as firmware would: no heap, one work array sized by the packages' SZ_W
 * macros, inputs and outputs in caller-owned arrays. */
#include <stdio.h>

#include "default_arm_n20.h"
#include "firmware_kinematics.h"

typedef fw_real_t real_t;

#ifdef REAL_FLOAT
#define R(x) x##f
#define FMT "%s %d %.9g\n"
#else
#define R(x) x
#define FMT "%s %d %.17g\n"
#endif

#define MAX2(a, b) ((a) > (b) ? (a) : (b))
#define NLP_SZ_W                                                       \
  MAX2(MAX2(MAX2(DEFAULT_ARM_N20_F_SZ_W, DEFAULT_ARM_N20_GRAD_F_SZ_W), \
            MAX2(DEFAULT_ARM_N20_G_SZ_W, DEFAULT_ARM_N20_JAC_G_SZ_W)), \
       DEFAULT_ARM_N20_HESS_L_SZ_W)
#define FW_SZ_W MAX2(MAX2(FW_ARM_POINTS_SZ_W, FW_CONSTRAINTS_SZ_W), FW_SAFETY_SZ_W)
#define SZ_W MAX2(NLP_SZ_W, FW_SZ_W)

#define N_W DEFAULT_ARM_N20_N_W
#define N_G DEFAULT_ARM_N20_N_G
#define N_P DEFAULT_ARM_N20_N_P
#define NNZ_JAC DEFAULT_ARM_N20_JAC_G_NNZ_OUT_0
#define NNZ_HESS DEFAULT_ARM_N20_HESS_L_NNZ_OUT_0

#define P_X0 DEFAULT_ARM_N20_P_X0
#define P_THETA_REF DEFAULT_ARM_N20_P_THETA_REF
#define P_Z_REQ(k) DEFAULT_ARM_N20_P_Z_REQ(k)
#define P_R_EFF DEFAULT_ARM_N20_P_R_EFF

static real_t work[SZ_W];
static real_t nlp_w[N_W], nlp_p[N_P], nlp_lambda[N_G];
static real_t out_f[1], out_grad[N_W], out_g[N_G], out_jac[NNZ_JAC], out_hess[NNZ_HESS];

static void print(const char* name, const real_t* v, int n) {
  int i;
  for (i = 0; i < n; ++i) printf(FMT, name, i, (double)v[i]);
}

/* Joint states (alpha, beta, gamma, theta), rad. */
static const real_t states[4][4] = {{R(0.0), R(0.0), R(0.0), R(0.0)},
                                    {R(0.3), R(-0.2), R(0.5), R(0.7)},
                                    {R(-0.4), R(0.6), R(-0.1), R(-1.2)},
                                    {R(0.1), R(0.25), R(0.9), R(2.5)}};
/* Objects: position (m), velocity (m/s), age (s), trigger distance (m). */
static const real_t objects[3][8] = {
    {R(2.0), R(1.0), R(0.3), R(-0.5), R(0.2), R(0.0), R(0.05), R(1.5)},
    {R(-1.5), R(2.5), R(0.0), R(0.3), R(-0.4), R(0.0), R(0.1), R(0.5)},
    {R(4.0), R(-3.0), R(0.8), R(-1.0), R(0.9), R(0.0), R(0.0), R(9.0)}};

static int kinematics(void) {
  int s, o;
  for (s = 0; s < 4; ++s) {
    real_t p2[3], p3[3], p4[3], reach[1], floor_r[1], ceiling[1];
    const real_t r_eff[1] = {R(3.2)};
    const real_t z_req[1] = {R(0.5)};
    {
      const real_t* arg[1];
      real_t* res[3];
      arg[0] = states[s];
      res[0] = p2, res[1] = p3, res[2] = p4;
      if (fw_arm_points(arg, res, work)) return 1;
    }
    {
      const real_t* arg[3];
      real_t* res[3];
      arg[0] = states[s], arg[1] = r_eff, arg[2] = z_req;
      res[0] = reach, res[1] = floor_r, res[2] = ceiling;
      if (fw_constraints(arg, res, work)) return 1;
    }
    print("p2", p2, 3), print("p3", p3, 3), print("p4", p4, 3);
    print("reach", reach, 1), print("floor", floor_r, 1), print("ceiling", ceiling, 1);
    for (o = 0; o < 3; ++o) {
      real_t d[FW_N_PREDICT], d_min[1], decision[1];
      const real_t* arg[5];
      real_t* res[3];
      arg[0] = p4, arg[1] = objects[o], arg[2] = objects[o] + 3, arg[3] = objects[o] + 6;
      arg[4] = objects[o] + 7;
      res[0] = d, res[1] = d_min, res[2] = decision;
      if (fw_safety(arg, res, work)) return 1;
      print("d", d, FW_N_PREDICT), print("d_min", d_min, 1), print("switch", decision, 1);
    }
  }
  return 0;
}

static int nlp(void) {
  const real_t sigma[1] = {R(1.0)};
  int i;
  /* Fixed inputs from integers, so that both platforms start from the same values. */
  for (i = 0; i < N_W; ++i) nlp_w[i] = R(0.01) * (real_t)((i * 37) % 101 - 50);
  for (i = 0; i < N_G; ++i) nlp_lambda[i] = R(0.02) * (real_t)((i * 53) % 97 - 48);
  /* p by the package's named blocks (x0, theta_ref, z_req_k, R_eff). */
  nlp_p[P_X0 + 0] = R(0.1), nlp_p[P_X0 + 1] = R(-0.2);
  nlp_p[P_X0 + 2] = R(0.3), nlp_p[P_X0 + 3] = R(0.4);
  nlp_p[P_THETA_REF] = R(1.0);
  for (i = 0; i < DEFAULT_ARM_N20_HORIZON; ++i) nlp_p[P_Z_REQ(i)] = R(0.5) + R(0.01) * (real_t)i;
  nlp_p[P_R_EFF] = R(3.2);
  {
    const real_t* arg[4];
    real_t* res[1];
    arg[0] = nlp_w, arg[1] = nlp_p, arg[2] = sigma, arg[3] = nlp_lambda;
    res[0] = out_f;
    if (default_arm_n20_f(arg, res, work)) return 1;
    res[0] = out_grad;
    if (default_arm_n20_grad_f(arg, res, work)) return 1;
    res[0] = out_g;
    if (default_arm_n20_g(arg, res, work)) return 1;
    res[0] = out_jac;
    if (default_arm_n20_jac_g(arg, res, work)) return 1;
    res[0] = out_hess;
    if (default_arm_n20_hess_l(arg, res, work)) return 1;
  }
  print("f", out_f, 1), print("grad_f", out_grad, N_W), print("g", out_g, N_G);
  print("jac_g", out_jac, NNZ_JAC), print("hess_l", out_hess, NNZ_HESS);
  return 0;
}

static int same_name(const char* a, const char* b) {
  while (*a && *a == *b) ++a, ++b;
  return *a == *b;
}

/* The layout table agrees with the macros: the block named there sits where its macro says. */
static int layout(void) {
  static const struct {
    const char* name;
    int offset, stride, size;
  } expected[] = {{"u", DEFAULT_ARM_N20_W_U(0), DEFAULT_ARM_N20_W_U(1) - DEFAULT_ARM_N20_W_U(0),
                   DEFAULT_ARM_N20_W_U_SIZE},
                  {"x", DEFAULT_ARM_N20_W_X(0), DEFAULT_ARM_N20_W_X(1) - DEFAULT_ARM_N20_W_X(0),
                   DEFAULT_ARM_N20_W_X_SIZE}};
  int b, e;
  for (e = 0; e < 2; ++e) {
    for (b = 0; b < DEFAULT_ARM_N20_W_BLOCK_NAMES_SIZE; ++b)
      if (same_name(default_arm_n20_w_block_names[b], expected[e].name)) break;
    if (b == DEFAULT_ARM_N20_W_BLOCK_NAMES_SIZE) return 1;
    if (default_arm_n20_w_blocks[3 * b] != expected[e].offset ||
        default_arm_n20_w_blocks[3 * b + 1] != expected[e].stride ||
        default_arm_n20_w_blocks[3 * b + 2] != expected[e].size)
      return 1;
  }
  printf(FMT, "w_x", 0, (double)DEFAULT_ARM_N20_W_X(0));
  printf(FMT, "p_z_req", 0, (double)P_Z_REQ(0));
  return 0;
}

int main(void) {
  if (layout() || kinematics() || nlp()) return 2;
  printf("done %d %d\n", (int)sizeof(real_t), (int)(sizeof work));
  return 0;
}
