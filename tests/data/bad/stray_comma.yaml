# expect: {file}:3:1: (document): a second YAML document starts here (after '---', or text the first cannot hold, such as a stray ','); give one document
# Found by fuzzing the sweep loader: on this, yaml-cpp 0.7's LoadAll yields empty documents forever.
,
