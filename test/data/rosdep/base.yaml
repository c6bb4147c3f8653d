# rosdistro 8468e88ccd523427f9131e39d2af0938f1c298b2 rosdep/base.yaml: the entries package.xml uses
{}
