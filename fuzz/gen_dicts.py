#!/usr/bin/env python3
"""Writes fuzz/dict/<target>.dict (libFuzzer dictionaries) from the seed corpora: the keys,
section names and keywords of each format, plus values that probe the edges (nan, inf, huge
numbers). Runs from any folder (`fuzz/gen_dicts.py`, or `python3 gen_dicts.py` in fuzz/). The
output is committed (CI reruns it and fails when the dictionaries it writes differ)."""
import os, re

EDGE = ["nan", "inf", "-inf", "+inf", "1e308", "-1e308", "1e-320", "-0.0", "0", "-1",
        "9223372036854775807", "18446744073709551616", "1e39"]
FLL_WORDS = """Engine: InputVariable: OutputVariable: RuleBlock: description: enabled: range:
lock-range: lock-previous: aggregation: defuzzifier: default: term: conjunction: disjunction:
implication: activation: rule: if then and or is not very somewhat extremely seldom any with
Triangle Trapezoid Rectangle Discrete Gaussian GaussianProduct Bell Cosine Spike Sigmoid
SigmoidDifference SigmoidProduct Ramp SShape ZShape PiShape Concave Binary Arc SemiEllipse
Constant Linear Function Centroid Bisector MeanOfMaximum SmallestOfMaximum LargestOfMaximum
WeightedAverage WeightedSum TakagiSugeno Tsukamoto Automatic Minimum Maximum AlgebraicProduct
AlgebraicSum BoundedDifference BoundedSum DrasticProduct DrasticSum EinsteinProduct
EinsteinSum HamacherProduct HamacherSum NilpotentMinimum NilpotentMaximum NormalizedSum
UnboundedSum General First Last Highest Lowest Proportional Threshold none true false
sin cos exp log sqrt pow""".split()
FIS_WORDS = """[System] [Input1] [Input2] [Output1] [Rules] Name= Type= Version= NumInputs=
NumOutputs= NumRules= AndMethod= OrMethod= ImpMethod= AggMethod= DefuzzMethod= Range=
NumMFs= MF1= MF2= NumSamplePoints= 'mamdani' 'sugeno' 'trimf' 'trapmf' 'gaussmf' 'gauss2mf'
'gbellmf' 'sigmf' 'dsigmf' 'psigmf' 'smf' 'zmf' 'pimf' 'constant' 'linear' 'min' 'max'
'prod' 'probor' 'sum' 'centroid' 'bisector' 'mom' 'som' 'lom' 'wtaver' 'wtsum' , : ( ) [ ]""".split()
URDF_WORDS = """<robot </robot> <link </link> <joint </joint> <inertial> </inertial> <origin
<mass <inertia <parent <child <axis <limit <mimic <collision> </collision> <visual> </visual>
<geometry> </geometry> <box <sphere <cylinder <mesh <transmission <gazebo name= type= xyz=
rpy= value= ixx= ixy= ixz= iyy= iyz= izz= link= lower= upper= effort= velocity= joint=
multiplier= offset= size= radius= length= filename= scale= revolute continuous fixed
prismatic floating planar package:// /> &amp; &lt; <!-- --> <?xml""".split()
JSON_WORDS = ["{", "}", "[", "]", ":", ",", "null", "true", "false", "\"\""]

def toml_words(files):
    w = set()
    for f in files:
        for line in open(f, errors="replace"):
            m = re.match(r"\s*\[+([^\]]+)\]+", line)
            if m:
                w.add("[" + m.group(1) + "]")
                w.update(m.group(1).split("."))
            m = re.match(r"\s*([\"A-Za-z0-9_.-]+)\s*=", line)
            if m:
                w.add(m.group(1) + " = ")
    return w | {"[[", "]]", "{", "}", "\"\"\"", "'''", "= [", "true", "false"}

def json_keys(files):
    w = set()
    for f in files:
        w.update("\"%s\"" % k for k in re.findall(r'"([A-Za-z_.0-9]+)"', open(f, errors="replace").read()))
    return w

def seeds(t):
    d = os.path.join("corpus", t)
    return [os.path.join(d, f) for f in sorted(os.listdir(d))]

def write(t, words):
    words = sorted(set(words) | set(EDGE))
    with open(os.path.join("dict", t + ".dict"), "w") as out:
        out.write("# libFuzzer dictionary of the `%s` target (fuzz/gen_dicts.py)\n" % t)
        for x in words:
            out.write('"%s"\n' % x.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\x0A"))

os.chdir(os.path.dirname(os.path.abspath(__file__)))  # runs from any folder: paths are fuzz/'s
os.makedirs("dict", exist_ok=True)
sc = toml_words(seeds("scenario"))
write("scenario", sc)
write("recovery", sc)
write("body", toml_words(seeds("body")))
write("param", [w.strip(" =") + "=" for w in sc if "=" in w] + [":", ",", "pid", "fuzzy", "true", "false", "[2]", ".0."])
write("fis", FIS_WORDS)
write("fll", FLL_WORDS)
write("urdf", URDF_WORDS)
write("dynamics", JSON_WORDS + ['"q"', '"v"', '"a"', '"tau"', '"impact"', '"link"', '"point"', '"kind"', '"base_vel"'])
write("resume", JSON_WORDS + sorted(json_keys(seeds("resume"))) + ['"baseline"', '"pid"', '"fuzzy"', "0.25", "\n"])
write("settings", JSON_WORDS + sorted(json_keys(seeds("settings"))) + ['"View3d"', '"Plots"', '"Fuzzy"', '"Stick"', '"Ghost"', '"Hidden"'])
