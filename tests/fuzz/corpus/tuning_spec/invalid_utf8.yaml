description: "bad ÿþ bytes"
variables: [q0]
scenarios: {list: [{name: a}]}
