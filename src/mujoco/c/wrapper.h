/* Headers bindgen reads: Debian's MuJoCo 2.2.2, OSMesa, and our error-trap shim. */
#include <mujoco/mujoco.h>
#include <GL/osmesa.h>
#include "shim.h"
