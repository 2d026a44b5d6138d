"""numpydoc's docstring template, compiled once per builder (``docs/conf.py`` installs it).

``numpydoc.docscrape_sphinx.get_doc_object`` makes a new Jinja environment, and so compiles
``numpydoc_docstring.rst`` again, for each of the ~2000 docstrings and signatures the site
reads: a fifth of the build's time.  :func:`get_doc_object_once` returns the same function with
the compiled template kept (the same loader and template: the same pages);
``benchmarks/bench_docs.py`` times the two.
"""

from __future__ import annotations

import os


def get_doc_object_once():
    """A drop-in ``get_doc_object`` for ``numpydoc.numpydoc`` that compiles the template once per builder."""
    from numpydoc import docscrape_sphinx as sphinx_doc

    made = {}

    def template(builder):
        folders = [os.path.join(os.path.dirname(sphinx_doc.__file__), "templates")]
        if builder is None:
            loader = sphinx_doc.FileSystemLoader(folders)
        else:
            loader = sphinx_doc.BuiltinTemplateLoader()
            loader.init(builder, dirs=folders)
        return sphinx_doc.SandboxedEnvironment(loader=loader).get_template("numpydoc_docstring.rst")

    def get_doc_object(obj, what=None, doc=None, config=None, builder=None):
        config = {} if config is None else config
        if id(builder) not in made:
            made[id(builder)] = (builder, template(builder))  # the builder kept: its id stays its own
        config["template"] = made[id(builder)][1]
        return sphinx_doc.get_doc_object_orig(obj, what=what, doc=doc, config=config,
                                              class_doc=sphinx_doc.SphinxClassDoc,
                                              func_doc=sphinx_doc.SphinxFunctionDoc, obj_doc=sphinx_doc.SphinxObjDoc)

    return get_doc_object
