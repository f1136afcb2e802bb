/* The build's own check: meltran_viz.native.status() imports it to tell "built" from "no compiler". */
#define PY_SSIZE_T_CLEAN
#include <Python.h>

static PyObject *fma_free(PyObject *self, PyObject *const *args, Py_ssize_t n) {
    /* a * b + c rounded twice (as numpy's multiply then add): a fused multiply-add would round once. */
    if (n != 3) {
        PyErr_SetString(PyExc_TypeError, "fma_free(a, b, c) takes 3 floats");
        return NULL;
    }
    double a = PyFloat_AsDouble(args[0]), b = PyFloat_AsDouble(args[1]), c = PyFloat_AsDouble(args[2]);
    if (PyErr_Occurred()) return NULL;
    return PyFloat_FromDouble(a * b + c);
}

static PyMethodDef methods[] = {
    {"fma_free", (PyCFunction)(void (*)(void))fma_free, METH_FASTCALL, "a * b + c, rounded after each operation"},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_c_probe", "The kernels' build check.", -1, methods};

PyMODINIT_FUNC PyInit__c_probe(void) { return PyModule_Create(&module); }
