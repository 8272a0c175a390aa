/* Error trapping around MuJoCo calls.
 *
 * MuJoCo reports fatal errors through mju_user_error and does not expect it to
 * return. Rust must not unwind through C frames, so the handler lives here in C:
 * inside a guarded call (gs_* below) it records the message and longjmps back to
 * the guard, which returns non-zero. Only C frames (the shim and MuJoCo) are
 * skipped by the jump. Outside a guard the handler prints and aborts, so MuJoCo
 * never writes MUJOCO_LOG.TXT, waits for Enter or calls exit().
 */
#ifndef GRASPSIM_SHIM_H
#define GRASPSIM_SHIM_H
#include <mujoco/mujoco.h>

void gs_install_handlers(void);
/* Last error / warning text seen on this thread (empty string if none). */
const char* gs_last_error(void);
const char* gs_last_warning(void);
int gs_warning_count(void);
void gs_clear_warnings(void);

/* Guarded calls: 0 on success, 1 if MuJoCo raised an error (see gs_last_error). */
int gs_load_xml(const char* filename, const mjVFS* vfs, char* err, int errsz, mjModel** out);
int gs_step(const mjModel* m, mjData* d);
int gs_forward(const mjModel* m, mjData* d);
int gs_make_data(const mjModel* m, mjData** out);
int gs_copy_model(const mjModel* m, mjModel** out);
int gs_make_context(const mjModel* m, mjrContext* con, int fontscale);
int gs_make_scene(const mjModel* m, mjvScene* scn, int maxgeom);
int gs_render_offscreen(const mjModel* m, mjData* d, const mjvOption* opt, mjvCamera* cam,
                        mjvScene* scn, mjrContext* con, int width, int height,
                        unsigned char* rgb, float* depth);
/* Raises msg through mju_error inside a guard: exercises the trap end to end. */
int gs_raise_error(const char* msg);
#endif
