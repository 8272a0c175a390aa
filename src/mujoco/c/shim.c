#include "shim.h"
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static _Thread_local jmp_buf* gs_jump = NULL;
static _Thread_local char gs_error[1024];
static _Thread_local char gs_warning[1024];
static _Thread_local int gs_nwarning = 0;

static void gs_error_handler(const char* msg) {
  snprintf(gs_error, sizeof gs_error, "%s", msg);
  if (gs_jump) longjmp(*gs_jump, 1);
  fprintf(stderr, "graspsim: fatal MuJoCo error outside a guarded call: %s\n", msg);
  abort();
}

static void gs_warning_handler(const char* msg) {
  snprintf(gs_warning, sizeof gs_warning, "%s", msg);
  gs_nwarning++;
}

void gs_install_handlers(void) {
  mju_user_error = gs_error_handler;
  mju_user_warning = gs_warning_handler;
}

const char* gs_last_error(void) { return gs_error; }
const char* gs_last_warning(void) { return gs_warning; }
int gs_warning_count(void) { return gs_nwarning; }
void gs_clear_warnings(void) { gs_nwarning = 0; gs_warning[0] = 0; }

/* GUARD(statements): run body with the error trap armed; nested guards restore the outer one. */
#define GUARD(...)                          \
  do {                                       \
    jmp_buf here;                            \
    jmp_buf* volatile outer = gs_jump;       \
    gs_error[0] = 0;                         \
    if (setjmp(here)) {                      \
      gs_jump = outer;                       \
      return 1;                              \
    }                                        \
    gs_jump = &here;                         \
    __VA_ARGS__;                                  \
    gs_jump = outer;                         \
    return 0;                                \
  } while (0)

int gs_load_xml(const char* filename, const mjVFS* vfs, char* err, int errsz, mjModel** out) {
  GUARD(*out = mj_loadXML(filename, vfs, err, errsz));
}
int gs_step(const mjModel* m, mjData* d) { GUARD(mj_step(m, d)); }
int gs_forward(const mjModel* m, mjData* d) { GUARD(mj_forward(m, d)); }
int gs_make_data(const mjModel* m, mjData** out) { GUARD(*out = mj_makeData(m)); }
int gs_copy_model(const mjModel* m, mjModel** out) { GUARD(*out = mj_copyModel(NULL, m)); }
int gs_make_context(const mjModel* m, mjrContext* con, int fontscale) {
  GUARD(mjr_makeContext(m, con, fontscale));
}
int gs_make_scene(const mjModel* m, mjvScene* scn, int maxgeom) {
  GUARD(mjv_makeScene(m, scn, maxgeom));
}
int gs_render_offscreen(const mjModel* m, mjData* d, const mjvOption* opt, mjvCamera* cam,
                        mjvScene* scn, mjrContext* con, int width, int height,
                        unsigned char* rgb, float* depth) {
  GUARD({
    mjrRect viewport = {0, 0, width, height};
    mjv_updateScene(m, d, opt, NULL, cam, mjCAT_ALL, scn);
    mjr_setBuffer(mjFB_OFFSCREEN, con);
    mjr_render(viewport, scn, con);
    mjr_readPixels(rgb, depth, viewport, con);
  });
}
int gs_raise_error(const char* msg) { GUARD(mju_error(msg)); }
